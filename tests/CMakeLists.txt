find_package(Catch2 CONFIG REQUIRED)
include(Catch)
add_executable(ltmc_tests
  test_main.cpp
  test_bitstream.cpp)
target_link_libraries(ltmc_tests PRIVATE ltmc_app_common Catch2::Catch2)
catch_discover_tests(ltmc_tests)
