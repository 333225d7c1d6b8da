// photon_io.h: photon files (CSV or JSON), as `vkd estimate --photons` reads them.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "vkd/photon.h"

namespace vkd {

/// Reads photons from CSV (header `px,py,pz,ax,ay,az,power,tri`) or JSON
/// ({"photons": [{"p": [..], "ancestor": [..], "power": w, "tri": i}, ...]}), by extension
/// (.csv or .json). Throws InputError naming the file and line of a bad row; `triangles` is the
/// scene's triangle count, for the range check of `tri`.
std::vector<Photon> load_photons(const std::string& path, std::size_t triangles);

}  // namespace vkd
