# The executables: thin front ends over the libraries.
add_executable(vpprox_case vpprox_case.cpp)
target_link_libraries(vpprox_case PRIVATE casestudy CLI11::CLI11)
vpprox_set_warnings(vpprox_case)
