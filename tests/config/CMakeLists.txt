hpp_add_gtest(config_test SOURCES config_node_test.cc LIBS hpp_core)
