# Fixed-capacity Eigen types, input errors, JSON writing and YAML reading with line numbers.
tendril_layer(tendril_base STATIC EXTERNAL Eigen3::Eigen yaml-cpp)
