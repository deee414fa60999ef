lt3b_add_stage(ephemeris
  bodies.cc
  epoch.cc
  forces.cc
  frame.cc
  fuel_system.cc
  min_time_system.cc
)
# No public header includes erfa.h: ERFA is linked only (a static library's consumers still link
# it, which find_package(lt3b) provides through cmake/FindERFA.cmake).
target_link_libraries(lt3b_ephemeris
  PUBLIC lt3b_indirect
  PRIVATE ERFA::erfa)
