target_sources(fedem PRIVATE
  contact_list.cpp
  material.cpp
  neighbor_search.cpp
  particles.cpp
  solver.cpp
  time_step.cpp)
