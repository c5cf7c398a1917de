target_sources(fedem PRIVATE
  mesh.cpp)
