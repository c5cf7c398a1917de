#pragma once
/// A small geogrid (2 longitudinal × 3 transverse members on 60 × 40 mm) for FE tests that need
/// ribs, junctions and apertures but must run in milliseconds.
#include "fedem/fe/geogrid.hpp"

namespace fedem::fe::testing {

inline GeogridParams small_geogrid_params(double thickness = 0.76e-3) {
  GeogridParams p;
  p.length = 0.06;
  p.width = 0.04;
  p.longitudinal_count = 2;
  p.transverse_count = 3;
  p.longitudinal_width = p.transverse_width = 5e-3;
  p.longitudinal_thickness = p.transverse_thickness = p.junction_thickness = thickness;
  p.elements_across = 1;
  p.elements_along = 2;
  return p;
}

}  // namespace fedem::fe::testing
