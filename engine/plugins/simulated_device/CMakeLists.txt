# trocar_simulated_device: a device plugin (trocar/device_plugin.h) that simulates an instrument,
# written in plain C to show the ABI needs nothing from C++. Built as a MODULE and loaded at run
# time with --device plugin:PATH/trocar_simulated_device.so[:ARGS]; tests/haptics loads it.
add_library(trocar_simulated_device MODULE simulated_device.c)
target_include_directories(trocar_simulated_device PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
set_target_properties(trocar_simulated_device PROPERTIES PREFIX "" C_STANDARD 11
                      C_STANDARD_REQUIRED ON C_VISIBILITY_PRESET hidden)
target_compile_options(trocar_simulated_device PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(trocar_simulated_device PRIVATE m)
