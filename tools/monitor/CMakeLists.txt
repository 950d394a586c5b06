# erc-monitor: the live dashboard and the live view for Foxglove (pure model and views,
# erc::monitor_core; ncurses view; DDS edge).
find_package(Curses REQUIRED)
add_library(erc_monitor_core STATIC monitor_model.cpp network_view.cpp replay.cpp session.cpp foxglove_view.cpp)
add_library(erc::monitor_core ALIAS erc_monitor_core)
target_link_libraries(erc_monitor_core PUBLIC erc::core erc::wire erc::recording erc::foxglove)

add_executable(erc-monitor erc_monitor.cpp dashboard.cpp)
target_include_directories(erc-monitor PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(erc-monitor PRIVATE erc::monitor_core erc::world_core erc::dds erc::cli ${CURSES_LIBRARIES})
