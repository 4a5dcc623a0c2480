# tests/haptics: the simulated device plugin and two broken fixture plugins are built first, and
# their paths reach the tests as compile definitions.
foreach(_fixture bad_abi_plugin not_a_plugin)
  add_library(trocar_test_${_fixture} MODULE ${CMAKE_CURRENT_LIST_DIR}/fixtures/${_fixture}.c)
  target_include_directories(trocar_test_${_fixture} PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
  set_target_properties(trocar_test_${_fixture} PROPERTIES PREFIX "" C_STANDARD 11
                        C_VISIBILITY_PRESET hidden)
  target_compile_options(trocar_test_${_fixture} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endforeach()
add_dependencies(${_target} trocar_simulated_device trocar_test_bad_abi_plugin
                 trocar_test_not_a_plugin)
target_compile_definitions(${_target} PRIVATE
  TROCAR_SIMULATED_DEVICE_PLUGIN="$<TARGET_FILE:trocar_simulated_device>"
  TROCAR_BAD_ABI_PLUGIN="$<TARGET_FILE:trocar_test_bad_abi_plugin>"
  TROCAR_NOT_A_PLUGIN="$<TARGET_FILE:trocar_test_not_a_plugin>")
