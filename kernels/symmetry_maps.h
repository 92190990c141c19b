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
//
// Growth checks only pairs within R_t, so a chain of partial maps across a smooth part can
// drift while every local pair keeps Eq. 2 and still cover most of the surface. A symmetry of
// the whole surface preserves every geodesic distance, so measure_symmetry_map_distortion
// compares far pairs too: for landmark samples l of the domain and every sample y,
// |d(l, y) - d(f(l), f(y))| with whole-surface geodesics (+inf where y has no image: the map
// is meant for the whole surface, so a smaller domain ranks it lower), and keeps the maps
// whose median stays within `max_distortion`.
#pragma once

#include <vector>

#include "kernels/geodesic_table.h"
#include "kernels/halfedge_mesh.h"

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
  // measure_symmetry_map_distortion: the landmarks per map (the first of a farthest-point
  // order over all samples that lie in the map's domain) and the median distortion a kept map
  // may have (mesh units; 0 keeps every map).
  int distortion_landmarks = 3;
  double max_distortion = 0;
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
  // Median over (landmark l, sample y) of |d(l, y) - d(f(l), f(y))| (mesh units; +inf where y
  // has no image), set by measure_symmetry_map_distortion; -1 before.
  double distortion = -1;
};

// The symmetry maps of `maps` (see the file comment), largest domain first (ties: first
// member). table: the geodesic table (S rows). Throws std::invalid_argument on a bad option, a
// map whose region and image differ in size, or a sample index out of range.
std::vector<SymmetryMap> assemble_symmetry_maps(const GeodesicTable& table, const std::vector<PartialMapView>& maps,
                                                const SymmetryMapOptions& options);

// True when `map` agrees with the dense map `image` (S entries, -1 outside its domain) of the
// same orientation, forward or inverted: of up to options.max_checks samples x of map's region
// (spread evenly), at least options.min_overlap are in image's domain (forward: image[x] is
// near map's f(x); inverted: image[f(x)] is near x) and at least options.min_agreement of those
// agree within options.agreement_distance. The join test of assembly, against one map.
bool partial_map_agrees(const GeodesicTable& table, const PartialMapView& map, const std::vector<int>& image,
                        const SymmetryMapOptions& options);

// True when the dense maps a and b (S images each, -1 outside the domain) are the same map:
// of up to options.max_checks evenly spread samples in both domains (at least
// options.min_overlap), a share of at least options.min_agreement have images within
// options.agreement_distance of each other (the join test of assembly, on whole maps). Throws
// std::invalid_argument when a and b differ in length.
bool dense_maps_agree(const GeodesicTable& table, const std::vector<int>& a, const std::vector<int>& b,
                      const SymmetryMapOptions& options);

// True when a map of `listed` has map's orientation and agrees with it (dense_maps_agree): the
// same symmetry found twice.
bool symmetry_map_listed(const GeodesicTable& table, const SymmetryMap& map, const std::vector<SymmetryMap>& listed,
                         const SymmetryMapOptions& options);

// The compositions of symmetry maps. The symmetries of a shape form a group, so f o g of two of
// them is one too: on a shape with an n-fold rotation, one found rotation and its powers give
// all n, and a mirror composed with the rotations gives the other mirrors (the octopus' eight
// tentacles, the arms of a dihedral body). Assembly finds a symmetry only where partial maps
// cover it; composition fills in the rest of the group from what was found.
// h = f o g on the samples x with g(x) in f's domain, orientation f's times g's, members f's
// then g's. A composition is kept when its domain holds at least options.min_domain_fraction of
// the samples and it is near neither the identity nor any map listed so far (two dense maps are
// near when, of up to options.max_checks samples of their shared domain spread evenly, at least
// options.min_overlap are shared and options.min_agreement of those have images within
// options.agreement_distance of each other). Rounds over every ordered pair of the maps listed
// so far (the input first) repeat until a round adds none or `max_new` were added. Returns the
// new maps only, in the order found, distortion unset (-1): deterministic, serial, O(pairs x S)
// per round. Throws std::invalid_argument when a map's image has other than table.num_rows()
// entries.
std::vector<SymmetryMap> compose_symmetry_maps(const GeodesicTable& table, const std::vector<SymmetryMap>& maps,
                                               const SymmetryMapOptions& options, int max_new);

// Sets every map's distortion (see the file comment) with whole-surface geodesics on `mesh`
// (sample_vertex: the S sample vertices the maps' sample indices refer to), removes the maps
// whose distortion exceeds options.max_distortion (when > 0) and orders the rest least
// distorted first (ties keep their order): the first is the map nearest an isometry of the
// whole surface. Landmarks are samples, so a map's landmark images f(l) are samples too;
// pairs whose d(f(l), f(y)) is not reached (another component) count as distorted by +inf.
// Runs the maps in parallel; the result does not depend on the thread count. Throws std::invalid_argument on a bad option.
void measure_symmetry_map_distortion(const HalfedgeMesh& mesh, const std::vector<int>& sample_vertex,
                                     std::vector<SymmetryMap>& maps, const SymmetryMapOptions& options);

}  // namespace rsym
