# A project outside LTMC that finds the installed package, as a player's build would.
cmake_minimum_required(VERSION 3.18)
project(ltmc_consumer LANGUAGES C CXX)
find_package(ltmc 0.1 CONFIG REQUIRED)
add_executable(player_shared ${PLAYER_SOURCE})
target_link_libraries(player_shared PRIVATE ltmc::ltmc)
add_executable(player_static ${PLAYER_SOURCE})
target_link_libraries(player_static PRIVATE ltmc::ltmc_static)
set_target_properties(player_static PROPERTIES LINKER_LANGUAGE CXX)
