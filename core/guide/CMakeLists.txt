#The global guide(docs / CONVENTIONS.md, Global guide) : clearance of a body configuration,
#goal configurations from a tip target, an OMPL path in the actuator space, a path follower for
#the real - time planner and the reach - task generator.OMPL stays inside the.cc files.
find_package(ompl REQUIRED)
#Debian's omplConfig.cmake appends the Boost development libraries OMPL was built with
#(serialization, filesystem, system), which libompl - dev does not install; libompl.so carries
#its own dependencies on their runtime libraries, and this code uses no Boost, so only the
#first entry, libompl itself, is linked.
    list(GET OMPL_LIBRARIES 0 TENDRIL_OMPL_LIBRARY)
        tendril_layer(tendril_guide STATIC DEPS tendril_planner EXTERNAL ${TENDRIL_OMPL_LIBRARY})
            target_include_directories(tendril_guide SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
