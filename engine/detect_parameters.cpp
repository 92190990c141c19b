#include "engine/detect_parameters.h"

#include <charconv>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "kernels/slippage_analysis.h"

namespace rsym {
namespace {

using Field = DetectParameterField;

// The --help sections. The few options most runs set come first (kMain); the others are
// grouped by what they tune, the budgets and the result-neutral performance knobs apart.
constexpr const char* kMain = "Most used";
constexpr const char* kScales = "Scale and sampling";
constexpr const char* kSlippage = "Slippage";
constexpr const char* kCandidates = "Discrete symmetries: candidate pairs and seeds (Section 4.1)";
constexpr const char* kGrowing = "Discrete symmetries: region growing (Eq. 2)";
constexpr const char* kSymmetryMaps = "Discrete symmetries: symmetry maps";
constexpr const char* kBudget = "Budget (time and memory)";
constexpr const char* kEmbedding = "Symmetry-factored embedding (Section 4.2)";
constexpr const char* kMesh = "Mesh preparation";
constexpr const char* kPerformance = kPerformanceGroup;
constexpr const char* kDerived = "Derived scales";

Field real(const char* key, const char* flag, const char* group, const char* help, double min, double max,
           double DetectParameters::*member) {
  Field field{key, flag, group, help, min, max};
  field.real = member;
  return field;
}

Field integer(const char* key, const char* flag, const char* group, const char* help, double min, double max,
              int DetectParameters::*member) {
  Field field{key, flag, group, help, min, max};
  field.integer = member;
  return field;
}

Field unsigned_integer(const char* key, const char* flag, const char* group, const char* help,
                       std::uint64_t DetectParameters::*member) {
  Field field{key, flag, group, help, 0, static_cast<double>(std::numeric_limits<std::uint64_t>::max())};
  field.unsigned_integer = member;
  return field;
}

// A field whose default is a sentinel for a rule (--help shows no default; the JSON holds the
// sentinel, and the value in force is stored with the stage's results).
Field with_rule(Field field) {
  field.show_default = false;
  return field;
}

// A field added after results files existed (DetectParameterField::absent_in_older_files).
Field added_later(Field field) {
  field.absent_in_older_files = true;
  return field;
}

Field derived(const char* key, const char* help, double (DetectParameters::*value)() const) {
  Field field{key, nullptr, kDerived, help};
  field.json_value = value;
  return field;
}

std::vector<Field> make_table() {
  using P = DetectParameters;
  return {
      real("target_area", nullptr, kScales, "surface area after scaling (Section 5)", 0, 0, &P::target_area),
      real("radius_fraction", "--radius-fraction", kMain, "r, the radius of the disks compared, as a fraction of R = sqrt(area / pi): 0.1 finds fingers "
           "and tentacle tips, 0.3 limbs", 1e-4, 1.0,
           &P::radius_fraction),
      real("spacing_fraction", "--spacing-fraction", kScales, "sample spacing s as a fraction of r", 1e-3, 10.0,
           &P::spacing_fraction),
      real("table_radius_factor", "--table-radius-factor", kScales, "geodesic table radius R_t as a multiple of r",
           0.1, 10.0, &P::table_radius_factor),
      unsigned_integer("seed", "--seed", kScales, "seed of the Poisson-disk sampling", &P::seed),
      integer("max_samples", "--max-samples", kBudget,
              "keep at most this many samples for the discrete stage and the file, a Poisson-disk subset of those "
              "at s, whose slippage disks still use every sample (0 = keep all)", 0, 100000000,
              &P::max_samples),
      real("remesh_edge_length", "--remesh-edge-length", kMesh,
           "isotropic remeshing to this edge length (area-100 units; 0 = off)", 0.0, 100.0, &P::remesh_edge_length),
      integer("max_faces", "--max-faces", kMesh, "cap on the remeshed face count", 100, 100000000, &P::max_faces),
      integer("rows_per_block", "--rows-per-block", kPerformance,
              "geodesic rows / slippage disks per parallel block (memory vs. scheduling overhead)", 1, 1000000,
              &P::rows_per_block),
      derived("R", "R = sqrt(area / pi)", &P::intrinsic_radius),
      derived("r", "r = radius_fraction * R", &P::radius),
      derived("sample_spacing", "s = spacing_fraction * r", &P::spacing),
      derived("table_radius", "R_t = table_radius_factor * r", &P::table_radius),
      with_rule(real("slippage_threshold", "--slippage-threshold", kSlippage,
                     "T: a disk slides along a direction whose normalized eigenvalue is at most T (default: from "
                     "epsilon, T = (epsilon / (L r))^2; stored as -1)",
                     0.0, 1e6, &P::slippage_threshold)),
      real("slippage_slide_length", "--slippage-slide-length", kMain,
           "the slippage tolerance: a disk slides along a direction when a slide of this many r stretches "
           "its distances by at most epsilon (RMS); larger makes fewer disks slippable",
           0.01, 1e6, &P::slippage_slide_length),
      real("seed_threshold_factor", "--seed-threshold-factor", kCandidates,
           "seeds are the samples with no normalized eigenvalue <= factor (r / 0.3 R)^2 (a strict tolerance)",
           0.0, 1e6, &P::seed_threshold_factor),
      integer("slippage_eigenvalues", nullptr, kSlippage, "smallest eigenvalues kept per sample", 0, 0,
              &P::slippage_eigenvalues),
      real("epsilon_factor", "--epsilon-factor", kMain,
           "epsilon, the stretch a symmetry may have (Eq. 2), in sample spacings", 0.01, 100.0, &P::epsilon_factor),
      real("candidate_spacing_fraction", "--candidate-spacing-fraction", kCandidates,
           "non-slippable samples enter the pairwise search this far apart (fraction of r)", 0.0, 10.0,
           &P::candidate_spacing_fraction),
      integer("max_candidates", "--max-candidates", kBudget, "cap on the candidate samples per shape", 0,
              100000000, &P::max_candidates),
      real("target_spacing_fraction", "--target-spacing-fraction", kCandidates,
           "the candidates' matches are sought among non-slippable samples this far apart (fraction of r)", 0.0,
           10.0, &P::target_spacing_fraction),
      real("wks_tolerance", "--wks-tolerance", kCandidates,
           "tau: largest scale-free WKS distance of a kept point pair (Section 4.1)", 0.0, 2.0, &P::wks_tolerance),
      integer("best_matches", "--best-matches", kCandidates,
              "k: each candidate keeps its k best targets by WKS distance (within tau)", 1, 100000, &P::best_matches),
      integer("context_rings", "--context-rings", kCandidates,
              "seed order: a source's kept targets are ranked by geodesic ring profiles over R_t in this many "
              "rings, then WKS (0 = WKS only)",
              0, 1000, &P::context_rings),
      real("wks_max_energy_factor", "--wks-max-energy-factor", kCandidates,
           "the finest detail the disks' wave-kernel signatures see: their highest energy is this / h^2 "
           "for mean edge length h, at most (8 / r)^2", 0.01, 1000.0,
           &P::wks_max_energy_factor),
      integer("alignments_per_pair", "--alignments-per-pair", kCandidates,
              "seeds per candidate pair and orientation (the best distinct WKM alignments)", 1, 1000,
              &P::alignments_per_pair),
      real("growth_radius_factor", "--growth-radius-factor", kBudget,
           "a region grows at most this multiple of r from its seed (0 = unlimited)", 0.0, 1000.0,
           &P::growth_radius_factor),
      integer("max_region", "--max-region", kBudget, "a region stops at this many samples (0 = unlimited)", 0,
              100000000, &P::max_region),
      integer("seeds_per_wave", "--seeds-per-wave", kGrowing, "seeds grown in parallel between coverage updates", 1,
              100000, &P::seeds_per_wave),
      real("coverage_spacings", "--coverage-spacings", kGrowing,
           "a kept map explains seeds whose target is within this many spacings of its image", 0.01, 100.0,
           &P::coverage_spacings),
      integer("seeds_per_source_turn", "--seeds-per-source-turn", kGrowing,
              "seed order: each source offers this many of its best seeds per turn (0 = all of one source's first)",
              0, 100000000, &P::seeds_per_source_turn),
      integer("max_seeds_grown", "--max-seeds-grown", kBudget, "cap on the seeds grown per shape (0 = no cap)", 0,
              100000000, &P::max_seeds_grown),
      integer("max_grown_samples", "--max-grown-samples", kMain,
              "the growth budget: no new wave of seeds once the grown maps hold this many samples in all "
              "(0 = no cap)", 0,
              2000000000, &P::max_grown_samples),
      integer("symmetry_map_extensions", "--symmetry-map-extensions", kBudget,
              "kept maps regrown to their full extent (no growth bounds) for the symmetry maps, best supported first", 0,
              100000, &P::symmetry_map_extensions),
      real("symmetry_map_min_domain", "--symmetry-map-min-domain", kSymmetryMaps,
           "partial maps that agree merge; a merged map covering this fraction of the samples is a symmetry map",
           0.0, 1.0, &P::symmetry_map_min_domain),
      real("symmetry_map_max_distortion", "--symmetry-map-max-distortion", kSymmetryMaps,
           "a symmetry map is kept when the median of |d(l, y) - d(f(l), f(y))| over far pairs is at most this "
           "many r (0 = keep all)",
           0.0, 100.0, &P::symmetry_map_max_distortion),
      integer("symmetry_map_landmarks", "--symmetry-map-landmarks", kSymmetryMaps,
              "one more symmetry map from the partial maps' mutually consistent correspondences and this many "
              "geodesic-distance landmarks (0 = none)",
              0, 1000, &P::symmetry_map_landmarks),
      integer("symmetry_map_compositions", "--symmetry-map-compositions", kSymmetryMaps,
              "at most this many more symmetry maps as compositions f o g of the kept ones (a shape's symmetries "
              "form a group: one rotation of the octopus gives the others), kept by the same distortion bound "
              "(0 = none)",
              0, 1000, &P::symmetry_map_compositions),
      real("spectral_map_max_distortion", "--spectral-map-max-distortion", kSymmetryMaps,
           "the involution of the whole surface's Laplace-Beltrami spectrum (Ovsjanikov et al. 2008) is kept "
           "as the first symmetry map, the dense map, if its distortion is at most this many r (0 = not tried)",
           0.0, 100.0, &P::spectral_map_max_distortion),
      real("spectral_map_above", "--spectral-map-above", kSymmetryMaps,
           "the spectral involution is tried unless a symmetry map from the partial maps has a distortion of "
           "at most this many r: such a map is already near an isometry and stays first (0 = always tried)",
           0.0, 100.0, &P::spectral_map_above),
      added_later(integer("spectral_maps", "--spectral-maps", kSymmetryMaps,
              "the spectral search returns up to this many distinct involutions; beyond the one tried as the "
              "dense map, each is kept as a further symmetry map under --symmetry-map-max-distortion unless a "
              "listed map is the same symmetry (a shape with several: the octopus' reflections and half turn); "
              "above 1 the search runs on every shape",
              1, 1000, &P::spectral_maps)),
      real("sfe_sigma", "--sfe-sigma", kEmbedding, "kernel width sigma, a fraction of the diameter: two samples are similar when one lies within "
           "about sigma diam of the other or of its images, C~ = exp(-(S / (sigma diam))^2)", 1e-6,
           100.0, &P::sfe_sigma),
      integer("sfe_dimensions", "--sfe-dimensions", kEmbedding, "eigenpairs of the symmetry-factored embedding", 1,
              1000, &P::sfe_dimensions),
  };
}

template <typename Number>
void append_number(std::string& out, Number value) {
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, value);
  out.append(text, written.ptr);
}

// A cursor over a to_json() text; every problem throws std::invalid_argument.
class JsonReader {
 public:
  explicit JsonReader(const std::string& text) : text_(text) {}

  void expect(char c) {
    skip_space();
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return;
    }
    fail(std::string("expected '") + c + "'");
  }
  // The next key's name (after a comma unless `first`), without consuming it; empty at the end
  // of the object or where no key follows.
  std::string peek_key(bool first) {
    skip_space();
    std::size_t at = at_;
    if (!first) {
      if (at >= text_.size() || text_[at] != ',') return {};
      at = space_end(at + 1);
    }
    if (at >= text_.size() || text_[at] != '"') return {};
    const std::size_t end = text_.find('"', at + 1);
    return end == std::string::npos ? std::string() : text_.substr(at + 1, end - at - 1);
  }
  void expect_key(const char* key) {
    expect('"');
    const std::size_t length = std::strlen(key);
    if (text_.compare(at_, length, key) != 0 || at_ + length >= text_.size() || text_[at_ + length] != '"')
      fail(std::string("expected key \"") + key + "\"");
    at_ += length + 1;
    expect(':');
  }
  template <typename Number>
  Number number(const char* key) {
    skip_space();
    const char* begin = text_.data() + at_;
    const char* end = text_.data() + text_.size();
    Number value{};
    const std::from_chars_result read = std::from_chars(begin, end, value);
    if (read.ec != std::errc() || (read.ptr < end && std::strchr(",} \t\n\r", *read.ptr) == nullptr))
      fail(std::string("\"") + key + "\": not a number of its type");
    at_ = static_cast<std::size_t>(read.ptr - text_.data());
    return value;
  }
  void expect_end() {
    skip_space();
    if (at_ != text_.size()) fail("text after the object");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("parameters: " + what + " at offset " + std::to_string(at_));
  }

 private:
  // The first position from `at` that is not white space.
  std::size_t space_end(std::size_t at) const {
    while (at < text_.size() && std::strchr(" \t\n\r", text_[at]) && text_[at] != '\0') ++at;
    return at;
  }
  void skip_space() { at_ = space_end(at_); }
  const std::string& text_;
  std::size_t at_ = 0;
};

}  // namespace

const std::vector<DetectParameterField>& detect_parameter_table() {
  static const std::vector<DetectParameterField> table = make_table();
  return table;
}

const std::vector<std::string>& detect_parameter_groups() {
  static const std::vector<std::string> groups = {kMain,   kScales,    kSlippage, kCandidates, kGrowing,
                                                  kSymmetryMaps, kBudget, kEmbedding, kMesh,   kPerformance};
  return groups;
}

double DetectParameters::slippage_threshold_in_force(double epsilon) const {
  if (slippage_threshold >= 0) return slippage_threshold;
  // epsilon is 0 when no two samples are within R_t (a mesh coarser than r): every disk is
  // then too small to analyse (class 0), whatever the threshold.
  if (!(epsilon > 0)) return 0;
  return slippage_threshold_for_stretch(epsilon, radius(), slippage_slide_length);
}

std::string DetectParameters::to_json() const {
  std::string json = "{";
  for (const Field& field : detect_parameter_table()) {
    if (json.size() > 1) json += ", ";
    json += '"';
    json += field.key;
    json += "\": ";
    if (field.json_value) append_number(json, (this->*field.json_value)());
    else if (field.real) append_number(json, this->*field.real);
    else if (field.integer) append_number(json, this->*field.integer);
    else append_number(json, this->*field.unsigned_integer);
  }
  return json + "}";
}

namespace {

// Whether `key` names a field after `field` in the table.
bool later_key(const Field& field, const std::string& key) {
  const std::vector<Field>& table = detect_parameter_table();
  for (auto it = table.begin() + (&field - table.data()) + 1; it != table.end(); ++it)
    if (key == it->key) return true;
  return false;
}

// parameters_from_json; `missing` counts the table's keys the text lacks (they keep their defaults).
DetectParameters parse_parameters(const std::string& json, int& missing) {
  DetectParameters parameters;
  JsonReader reader(json);
  reader.expect('{');
  bool first = true;
  missing = 0;
  for (const Field& field : detect_parameter_table()) {
    // A text of an older rsym lacks the keys added since: those keep their defaults. Any other
    // key where this one belongs is an error (expect_key below).
    const std::string next = reader.peek_key(first);
    if (field.absent_in_older_files && next != field.key && (next.empty() || later_key(field, next))) {
      ++missing;
      continue;
    }
    if (!first) reader.expect(',');
    first = false;
    reader.expect_key(field.key);
    if (field.integer) {
      const long long value = reader.number<long long>(field.key);
      if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
        reader.fail(std::string("\"") + field.key + "\": out of range");
      parameters.*field.integer = static_cast<int>(value);
    } else if (field.unsigned_integer) {
      parameters.*field.unsigned_integer = reader.number<std::uint64_t>(field.key);
    } else {
      const double value = reader.number<double>(field.key);
      if (field.real) {
        parameters.*field.real = value;
      } else if (value != (parameters.*field.json_value)()) {
        reader.fail(std::string("\"") + field.key + "\" does not follow from the parameters before it");
      }
    }
  }
  reader.expect('}');
  reader.expect_end();
  return parameters;
}

}  // namespace

DetectParameters parameters_from_json(const std::string& json) {
  int missing = 0;
  return parse_parameters(json, missing);
}

bool same_parameters(const std::string& json, const DetectParameters& parameters) {
  try {
    int missing = 0;
    const DetectParameters parsed = parse_parameters(json, missing);
    return missing == 0 && parsed.to_json() == parameters.to_json();
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace rsym
