# trocar_engine: physics only. Links Eigen and Bullet; never Lua, SQLite or VTK.
file(GLOB TROCAR_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(trocar_engine STATIC ${TROCAR_ENGINE_SOURCES})
target_include_directories(trocar_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Eigen is public: trocar/constrained_lsq.h and the FEM headers use Eigen types.
target_link_libraries(trocar_engine PUBLIC Threads::Threads ${CMAKE_DL_LIBS} Eigen3::Eigen
                                    PRIVATE trocar::bullet)
target_compile_definitions(trocar_engine PUBLIC TROCAR_VERSION="${PROJECT_VERSION}")
trocar_warnings(trocar_engine)

# Eigen and Bullet headers are third-party: SYSTEM so their warnings are not ours.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(trocar_engine SYSTEM PUBLIC ${_eigen_inc})

add_subdirectory(io)
add_subdirectory(plugins/simulated_device)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vtk/CMakeLists.txt AND TROCAR_BUILD_VTK)
  add_subdirectory(vtk)
endif()
