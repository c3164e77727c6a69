// Writes casco_current.nc, the synthetic tidal current of the casco_bay example: a CF
// NetCDF file like a CMEMS product (uo/vo on time x depth x lat x lon, longitudes in
// 0..360). Build and run from the repository root after `make`:
//   g++ -std=c++20 -Iinclude examples/ocean/make_current.cpp build/release/src/libauvplan_env.a
//       build/release/src/libauvplan_io.a build/release/src/libauvplan_core.a
//       -lnetcdf -lGeographicLib -lfmt -o /tmp/make_current && /tmp/make_current examples/ocean
// `/tmp/make_current DIR g2` writes g2_current.nc of the G2 current study instead.
#include <cmath>
#include <iostream>
#include <string>

#include "auvplan/env/grid.hpp"

namespace {

// The G2 study of docs/environment.md: a meandering eastward jet across a 10 x 10 km
// square north-east of (43.0 N, 70.0 W), strongest (0.7 m/s) along its middle.
void write_g2(const std::string& dir) {
  std::vector<double> lat;
  std::vector<double> lon;
  for (int k = 0; k <= 44; ++k) lat.push_back(42.99 + 0.0025 * k);
  for (int k = 0; k <= 56; ++k) lon.push_back(289.99 + 0.0025 * k);
  const std::vector<double> depth = {0.0, 50.0, 100.0};
  std::vector<double> u;
  std::vector<double> v;
  const double pi = std::acos(-1.0);
  for (const double z : depth) {
    const double decay = std::exp(-z / 200.0);
    for (const double la : lat) {
      for (const double lo : lon) {
        const double y = (la - 43.0) * 111100.0;
        const double x = (lo - 290.0) * 81300.0;
        const double axis = 5000.0 + 1500.0 * std::sin(2 * pi * x / 10000.0);
        const double jet = std::exp(-std::pow((y - axis) / 1500.0, 2));
        u.push_back(decay * (0.1 + 0.6 * jet));
        v.push_back(decay * 0.6 * jet * 1500.0 * 2 * pi / 10000.0 * std::cos(2 * pi * x / 10000.0));
      }
    }
  }
  auvplan::write_netcdf_grid(dir + "/g2_current.nc", lat, lon, depth,
                             {{"uo", "m s-1", "eastward_sea_water_velocity", u},
                              {"vo", "m s-1", "northward_sea_water_velocity", v}});
  std::cout << "wrote " << dir << "/g2_current.nc\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  if (argc > 2 && std::string(argv[2]) == "g2") {
    write_g2(dir);
    return 0;
  }
  std::vector<double> lat;
  std::vector<double> lon;
  for (int k = 0; k <= 20; ++k) lat.push_back(43.60 + 0.004 * k);
  for (int k = 0; k <= 20; ++k) lon.push_back(289.76 + 0.005 * k);  // 70.24 W .. 70.14 W
  const std::vector<double> depth = {0.0, 20.0, 60.0};
  std::vector<double> u;
  std::vector<double> v;
  for (const double z : depth) {
    const double decay = std::exp(-z / 40.0);  // the flood weakens with depth
    for (const double la : lat) {
      for (const double lo : lon) {
        // A flood tide setting north-east, strongest in a channel through the middle.
        const double across = (lo - 289.81) * 0.73 - (la - 43.64);
        const double channel = std::exp(-across * across / (2 * 0.012 * 0.012));
        u.push_back(decay * (0.15 + 0.55 * channel));
        v.push_back(decay * (0.10 + 0.40 * channel));
      }
    }
  }
  auvplan::write_netcdf_grid(dir + "/casco_current.nc", lat, lon, depth,
                             {{"uo", "m s-1", "eastward_sea_water_velocity", u},
                              {"vo", "m s-1", "northward_sea_water_velocity", v}},
                             true);
  std::cout << "wrote " << dir << "/casco_current.nc\n";
  return 0;
}
