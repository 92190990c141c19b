// Global symmetry maps assembled from the partial maps of region growing: one map per
// symmetry, giving every sample in its domain exactly one image.
//
// Region growing (isometric_region_growing.h, paper Section 4.1) finds partial maps f: V -> M,
// each from one seed; a symmetry of the whole shape is usually found as several of them
// (grown from different seeds, stopped where the stretch exceeded epsilon), and each map f
// also gives its inverse f^-1: f(V) -> V. Two such directed maps belong to one symmetry when
// they have the same orientation and agree where their domains overlap: at least
// `min_agreement` of the shared samples have images within `agreement_distance` of each other
// (measured on up to `max_checks` samples of the joining map's domain, spread evenly).
//
// Assembly is greedy and deterministic: directed maps are taken largest domain first (ties:
// lower map index, the map before its inverse); each joins the assembled map of its
// orientation with which it shares the most agreeing samples, when it shares at least
// `min_overlap` and agrees on at least min_agreement of them, and otherwise starts a new one. A
// joining map only adds images where the assembled map has none, so every image comes from
// the largest member that maps the sample. A symmetry map is reported when its domain holds at
// least `min_domain_fraction` of the samples: a map of most of the surface. Partial symmetries
// (an arm onto another arm of a body without a global symmetry) stay partial maps only.
//
// Work: O(maps x max_checks x assembled maps sharing a checked sample) table lookups, plus
// one pass over each domain.
#pragma once

#include <vector>

#include "kernels/geodesic_table.h"

namespace rsym {

// One partial map of region growing: region[i] -> image[i] (sample indices; GrownRegion).
struct PartialMapView {
  int orientation = 1;                     // +1 orientation preserving, -1 reversing
  const std::vector<int>* region = nullptr;
  const std::vector<int>* image = nullptr;
};

struct SymmetryMapOptions {
  // Geodesic distance (mesh units) under which two images of one sample agree. Required (> 0,
  // at most the table's R_t); the engine uses r.
  double agreement_distance = 0;
  double min_agreement = 0.8;        // fraction of the shared samples whose images agree
  int max_checks = 256;              // domain samples (evenly spread) the agreement is measured on
  int min_overlap = 8;               // of those, shared samples needed to join
  double min_domain_fraction = 0.5;  // of all samples: the domain a reported map covers
};

// One member of an assembled map: partial map `map` (index into the input), forward (+1) or
// inverted (-1).
struct SymmetryMapMember {
  int map = 0;
  int direction = 1;
};

struct SymmetryMap {
  int orientation = 1;
  std::vector<int> image;  // S: the image sample of each sample, -1 outside the domain
  int domain_size = 0;     // samples with an image
  std::vector<SymmetryMapMember> members;  // in the order they joined
};

// The symmetry maps of `maps` (see the file comment), largest domain first (ties: first
// member). table: the geodesic table (S rows). Throws std::invalid_argument on a bad option, a
// map whose region and image differ in size, or a sample index out of range.
std::vector<SymmetryMap> assemble_symmetry_maps(const GeodesicTable& table, const std::vector<PartialMapView>& maps,
                                                const SymmetryMapOptions& options);

}  // namespace rsym
