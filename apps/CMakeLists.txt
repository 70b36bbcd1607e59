# The executables: thin front ends over the libraries.
add_executable(vpprox_case vpprox_case.cpp)
target_link_libraries(vpprox_case PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_case)

add_executable(vpprox_stability_map vpprox_stability_map.cpp)
target_link_libraries(vpprox_stability_map PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_stability_map)
