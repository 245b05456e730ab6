hpp_add_gtest(nodes_test SOURCES asset_device_test.cc asset_node_test.cc node_faults_test.cc
              asset_node_bad_input_test.cc plant_node_settings_test.cc node_params_test.cc
              node_qos_test.cc
              LIBS hpp_asset_node hpp_grid_node hpp_plant_node hpp_hppc_node GTest::gmock)
target_compile_definitions(nodes_test PRIVATE HPP_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")

# The HPPC's model-based estimate (strategy #2 at the HPP level, issue #13), on in-process runs.
hpp_add_gtest(hppc_model_based_test SOURCES hppc_model_based_test.cc LIBS hpp_inprocess GTest::gmock)
target_compile_definitions(hppc_model_based_test PRIVATE HPP_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")
