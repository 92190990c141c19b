// The names of the rsym results file (docs/FORMAT.md): every group, dataset and attribute the
// writer (io/result_file.h) writes and the reader (io/result_reader.h) reads, in one place.
// Dataset constants are absolute HDF5 paths; attribute constants are names on their group.
#pragma once

#include <string>

namespace rsym {

// The version the writer stamps in format_version.
constexpr int kResultFormatVersion = 3;
// Every format_version the reader (io/result_reader.h) accepts; other files are refused.
// Version 1 stored the candidate, map and pair tables as float64 matrices without column names;
// version 2 is version 3 with one scale (no scale_count, no /scales).
constexpr int kReadableResultFormatVersions[] = {2, 3};

// The normalization of /slippage/eigenvalues, stored as an attribute (see kernels/slippage_analysis.h).
constexpr const char* kSlippageNormalization =
    "mu = lambda / (trace(A) / 2n): eigenvalues of the 2n x 2n tangent-frame Hessian of Eq. 9 "
    "divided by their mean";

namespace result_schema {

// Root group attributes.
namespace root {
constexpr const char* kGroup = "/";
constexpr const char* kFormatVersion = "format_version";
constexpr const char* kRsymVersion = "rsym_version";
constexpr const char* kCommandLine = "command_line";
constexpr const char* kCreatedUtc = "created_utc";
constexpr const char* kInputPath = "input_path";
constexpr const char* kInputSha256 = "input_sha256";
constexpr const char* kParameters = "parameters";
constexpr const char* kAreaScale = "area_scale";
constexpr const char* kIntrinsicRadius = "R";
constexpr const char* kRadius = "r";
constexpr const char* kSampleSpacing = "sample_spacing";
constexpr const char* kScaleCount = "scale_count";  // int64, K >= 1; absent: 1
}  // namespace root

// A file of K scales holds scale 0 at the root and scale k = 1 .. K-1 in the group
// /scales/<k>, laid out as the root is (its own copy of the root attributes, and /mesh as a
// soft link to the root's): every path below is read inside that group for scale k.
namespace scales {
constexpr const char* kGroup = "/scales";
inline std::string group(int scale) { return scale == 0 ? std::string("/") : std::string(kGroup) + "/" + std::to_string(scale); }
}  // namespace scales

namespace mesh {
constexpr const char* kGroup = "/mesh";
constexpr const char* kVertices = "/mesh/vertices";
constexpr const char* kFaces = "/mesh/faces";
constexpr const char* kInputVertex = "/mesh/input_vertex";
constexpr const char* kNearestProcessedVertex = "/mesh/nearest_processed_vertex";
}  // namespace mesh

namespace samples {
constexpr const char* kGroup = "/samples";
constexpr const char* kVertex = "/samples/vertex";
constexpr const char* kTangentFrame = "/samples/tangent_frame";
constexpr const char* kBoundaryDistance = "/samples/boundary_distance";
}  // namespace samples

namespace geodesics {
constexpr const char* kGroup = "/geodesics";
constexpr const char* kOffsets = "/geodesics/offsets";
constexpr const char* kNeighbor = "/geodesics/neighbor";
constexpr const char* kDistance = "/geodesics/distance";
constexpr const char* kDirection = "/geodesics/direction";
constexpr const char* kMaxDistance = "max_distance";  // attribute
}  // namespace geodesics

namespace slippage {
constexpr const char* kGroup = "/slippage";
constexpr const char* kEigenvalues = "/slippage/eigenvalues";
constexpr const char* kSlippability = "/slippage/slippability";
constexpr const char* kDiskSize = "/slippage/disk_size";
constexpr const char* kMeanEigenvalue = "/slippage/mean_eigenvalue";
// Attributes.
constexpr const char* kThreshold = "threshold";
constexpr const char* kThresholdRule = "threshold_rule";
constexpr const char* kNormalization = "normalization";
constexpr const char* kRadius = "radius";
constexpr const char* kDiskSizeMin = "disk_size_min";
constexpr const char* kDiskSizeMax = "disk_size_max";
constexpr const char* kDiskSizeMean = "disk_size_mean";
}  // namespace slippage

namespace discrete {
constexpr const char* kGroup = "/discrete";
constexpr const char* kCandidateSamples = "/discrete/candidate_samples";
// Three tables, each a group with one 1-D dataset per named column, all of one length.
// The point pairs kept by descriptor pruning (Q entries).
namespace candidates {
constexpr const char* kGroup = "/discrete/candidates";
constexpr const char* kSourceSample = "/discrete/candidates/source_sample";        // int32
constexpr const char* kTargetSample = "/discrete/candidates/target_sample";        // int32
constexpr const char* kWksDistance = "/discrete/candidates/wks_distance";          // float64
constexpr const char* kContextDistance = "/discrete/candidates/context_distance";  // float64
}  // namespace candidates
// The grown maps that found pairs (M entries; entry index = map id).
namespace maps {
constexpr const char* kGroup = "/discrete/maps";
constexpr const char* kSourceSample = "/discrete/maps/source_sample";  // int32, the seed's source
constexpr const char* kTargetSample = "/discrete/maps/target_sample";  // int32, the seed's target
constexpr const char* kAngle = "/discrete/maps/angle";                 // float64
constexpr const char* kOrientation = "/discrete/maps/orientation";     // int32, +1 or -1
constexpr const char* kRegionSize = "/discrete/maps/region_size";      // int32
constexpr const char* kMaxStretch = "/discrete/maps/max_stretch";      // float64
}  // namespace maps
// The (epsilon, r)-symmetric sample pairs (P entries).
namespace pairs {
constexpr const char* kGroup = "/discrete/pairs";
constexpr const char* kSample = "/discrete/pairs/sample";    // int32
constexpr const char* kImage = "/discrete/pairs/image";      // int32
constexpr const char* kMap = "/discrete/pairs/map";          // int32, row of the maps table
constexpr const char* kStretch = "/discrete/pairs/stretch";  // float64
}  // namespace pairs
// The global symmetry maps (kernels/symmetry_maps.h) on the input mesh's vertex ids.
constexpr const char* kSymmetryMaps = "/discrete/symmetry_maps";              // G x V_input int32
constexpr const char* kSymmetryMapInfo = "/discrete/symmetry_map_info";       // G x 4 int32
constexpr const char* kSymmetryMapMembers = "/discrete/symmetry_map_members"; // K x 3 int32
constexpr const char* kSymmetryMapDistortion = "/discrete/symmetry_map_distortion"; // G x 1 float64
constexpr const char* kEpsilon = "epsilon";  // attribute; the int64 counts are attributes too
// Attribute: the slippage tolerance the discrete stage's seeds are non-slippable at (written
// by detect, kept by `rsym reclassify`).
constexpr const char* kSlippageThreshold = "slippage_threshold";
}  // namespace discrete

namespace sfe {
constexpr const char* kGroup = "/sfe";
constexpr const char* kEmbedding = "/sfe/embedding";
constexpr const char* kEigenvalues = "/sfe/eigenvalues";
constexpr const char* kSigma = "sigma";  // attribute
}  // namespace sfe

// float64 attributes "<stage>" + kSecondsSuffix.
namespace timing {
constexpr const char* kGroup = "/timing";
constexpr const char* kSecondsSuffix = "_seconds";
}  // namespace timing

}  // namespace result_schema
}  // namespace rsym
