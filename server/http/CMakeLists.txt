# The HTTP/1.1 transport (Boost.Beast and Asio, header-only in Boost 1.74) and the Prometheus
# metrics registry. It knows no routes: the API layer gives it a handler.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

add_library(sunroute_http STATIC
  server.cpp
  session.cpp
  work_queue.cpp
  framing.cpp
  metrics.cpp
  load_client.cpp
)
target_include_directories(sunroute_http PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sunroute_http PUBLIC Boost::headers Threads::Threads
                      PRIVATE sunroute_warnings)
