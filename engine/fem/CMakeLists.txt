# trocar_fem: the reference finite elements the spring models are measured against (linear and
# corotational 4- and 10-node tetrahedra, the Morley plate triangle).
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(fem SOURCES ${_sources})
target_link_libraries(trocar_fem PUBLIC trocar_engine)
