# Counting global operator new/delete, for the tendril binary's bench and the tests: an object
# library, so that the replacements are always linked in where it is used.
tendril_layer(tendril_alloc_counter OBJECT)
