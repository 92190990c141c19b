// Local Wave Kernel Signature (WKS) and Wave Kernel Map (WKM) over geodesic r-disks (paper,
// Section 4.1, Eq. 11-13, and Section 5.1; Aubry, Schlickewei and Cremers, "The Wave Kernel
// Signature: A Quantum Mechanical Approach to Shape Analysis", ICCV workshops 2011).
//
// The paper prunes candidate pairs (s, t) of non-slippable samples whose WKS disagree by more
// than tau, and computes the WKS over the geodesic r-neighbourhood U of each sample only (not
// the whole surface, which would contradict the partial symmetry model). Pipeline for one
// sample: extract_geodesic_patch (the submesh of U) -> laplace_spectrum (cotangent
// Laplace-Beltrami with Neumann boundary) -> wave_kernel_signature / wave_kernel_map on the
// energy grid that wave_kernel_energies derives ONCE per shape from r and the mesh resolution.
//
// Conventions (the Options comments below give the reasons for the defaults):
//  * Laplacian: L phi = lambda M phi, L = cotangent stiffness (positive semi-definite, rows sum
//    to 0), M = diagonal mixed Voronoi areas (Meyer, Desbrun, Schroeder, Barr 2003). Open
//    patches get the natural (Neumann) boundary condition of the FEM stiffness matrix.
//    Eigenvectors are M-orthonormal: Phi^T M Phi = I.
//  * WKS / WKM (Aubry): with w_k(e) = exp(-(e - log E_k)^2 / (2 sigma^2)), sigma a STANDARD
//    DEVIATION in log-energy (Aubry's reference code divides by 2 sigma^2; the paper's
//    "2 sigma" in the exponent is read as the same formula with sigma denoting the variance),
//        WKS_e(x)    = C_e sum_k phi_k(x)^2      w_k(e),
//        WKM_e(x, y) = C_e sum_k phi_k(x) phi_k(y) w_k(e)      (Eq. 11),
//    C_e = 1 / sum_k w_k(e), sums over the non-zero eigenvalues only.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kernels/halfedge_mesh.h"
#include "kernels/local_geodesics.h"
#include "kernels/triangle_mesh.h"

namespace rsym {

// ---------------------------------------------------------------------------------------------
// Geodesic disk submesh.

struct GeodesicPatch {
  // The disk's triangles, re-indexed, orientation of the input kept. Vertices: first the
  // num_mesh_vertices mesh vertices within the radius (ascending mesh index), then the cut
  // points on the rim (clip_at_radius), ordered by (inside vertex, outside vertex).
  TriangleMesh mesh;
  std::vector<int> mesh_vertex;  // patch vertex -> vertex of the input mesh, -1 for a cut point
  int num_mesh_vertices = 0;
  int center = -1;               // patch index of the centre vertex
  // Cut point i (patch vertex num_mesh_vertices + i) lies on the mesh edge (inside u,
  // outside w) = cut_edge[i] at (1 - t) p_u + t p_w, t = cut_weight[i] in (snap_fraction, 1).
  std::vector<std::array<int, 2>> cut_edge;
  std::vector<double> cut_weight;
};

struct GeodesicPatchOptions {
  // true (default): the faces crossing the rim are clipped along the level set d = radius, with
  // d linear along each edge (marching triangles), so the patch area and boundary follow the
  // geodesic circle to O(h^2) instead of the staircase of whole faces (measured on arms_body at
  // r / h = 4: whole-face patch areas scatter by 10 % between congruent disks, which moves the
  // eigenvalues -- and the WKS -- by as much). false: only whole faces with all three vertices
  // within the radius.
  bool clip_at_radius = true;
  // A cut point closer than snap_fraction (of the edge) to its inside vertex is moved onto that
  // vertex (no sliver triangles).
  double snap_fraction = 0.05;
};

// The submesh of the geodesic disk of radius `radius` around the source of `solved` (the
// centre): the faces of `mesh` within the radius (clipped at it, see GeodesicPatchOptions),
// restricted to those connected through shared edges to the centre's fan (the connected piece
// containing the centre; a neighbouring arm or fold that re-enters the radius without a path
// through the disk is left out). d is solved.distance(v): `solved` must have been solved on
// `mesh` from the centre with max_distance >= radius (the solver settles its front two edge
// lengths further, so the outside ends of rim edges have distances too). Cost O(vertices
// reached). If no face incident to the centre lies within the radius, the patch has the centre
// as its only vertex and no faces.
GeodesicPatch extract_geodesic_patch(const HalfedgeMesh& mesh, const LocalGeodesicSolver& solved,
                                     double radius, const GeodesicPatchOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Laplace-Beltrami spectrum of a patch.

struct LaplaceSpectrum {
  Eigen::VectorXd eigenvalues;   // k, ascending; the first is ~0 (constant mode, Neumann)
  Eigen::MatrixXd eigenvectors;  // n x k, column j = phi_j, M-orthonormal (Phi^T M Phi = I)
};

struct LaplaceSpectrumOptions {
  // 0: all n eigenpairs by the dense solver (the paper, Section 5.1: "number of eigenvalues
  // equal to the rank of the matrix"), unless max_eigenvalue is set. k > 0: only the k
  // smallest, by shift-invert Lanczos (Spectra::SymEigsShiftSolver on a sparse LDLT of the
  // shifted operator) when n >= dense_below, else the first k of the dense solve.
  int max_eigenpairs = 0;
  // > 0 (and max_eigenpairs == 0): at least every eigenpair with lambda <= max_eigenvalue
  // (pass WaveKernelEnergies::max_eigenvalue). For n >= dense_below by Lanczos with k from
  // Weyl's law for the patch's area and rim length (+ 25 %, + 8), doubled until the k-th
  // eigenvalue exceeds max_eigenvalue; below dense_below all n (dense).
  double max_eigenvalue = 0;
  // Patches of fewer vertices always use the dense solver (Eigen::SelfAdjointEigenSolver on
  // M^-1/2 L M^-1/2, which equals the generalized problem because M is diagonal). Measured
  // crossover against Lanczos with max_eigenvalue from the default grid: ~100 vertices
  // (docs/SCALING.md, "Kernel timings").
  int dense_below = 100;
  // Lanczos: Krylov dimension max(ncv, 2k + 1) (capped at n), relative tolerance, iteration cap.
  int ncv = 0;
  double tolerance = 1e-10;
  int max_iterations = 1000;
};

// Cotangent stiffness matrix L (n x n, symmetric, PSD, rows sum to 0) and lumped mixed-Voronoi
// mass (n, positive, sums to the area) of a triangle mesh. Throws InvalidInputException for a
// mesh without faces, a degenerate face, or a vertex used by no face.
struct LaplaceOperator {
  Eigen::SparseMatrix<double> stiffness;  // n x n
  Eigen::VectorXd mass;
};

LaplaceOperator laplace_operator(const TriangleMesh& patch);

// Spectrum of L phi = lambda M phi on `patch`. Throws InvalidInputException as
// laplace_operator, and SolverException if an eigensolver fails.
LaplaceSpectrum laplace_spectrum(const TriangleMesh& patch, const LaplaceSpectrumOptions& options = {});

// ---------------------------------------------------------------------------------------------
// The energy grid.

struct WaveKernelOptions {
  int num_energies = 100;     // M = 100 energy scales (paper, Section 5.1)
  double wks_variance = 7.0;  // sigma = wks_variance * (grid step in log energy) (Aubry's code)
  // Upper end of the grid: E_max = min(max_energy_factor / h^2, (max_energy_radius_factor / r)^2).
  //  * 1 / h^2 (wavelength 2 pi h): the cotangent spectrum of a mesh of edge h reaches 6 / h^2
  //    (regular triangulation), but its upper part depends on the triangulation, not the
  //    geometry: the relative eigenvalue error grows like (k h)^2 / 12 and at k h = 1 it is
  //    already ~8 %, comparable to the band width sigma (~0.1-0.2 in log E), so two congruent
  //    disks meshed differently get different WKS there. On the arms_body tips (r / h = 4 and
  //    7.3) factor 1 separates the tip-tip from the tip-other distances (relative L2 distance,
  //    see wave_kernel_signature_distance) by the widest worst-case margin of the factors
  //    measured. On TOSCA cat0 (5k vertices, r / h ~ 4) the same cap leaves about one radial
  //    eigenfunction in the grid; a larger factor ranks the true mirror images of such shapes
  //    higher by WKS distance, but the arms' tips no longer separate from the rest. So the
  //    factor is 1, and rsym detect --wks-max-energy-factor overrides it (the measurements:
  //    docs/DISCRETE.md, "The WKS energy grid").
  //  * (8 / r)^2: on fine meshes (r / h > 8) the grid stops at a fixed multiple of the disk's
  //    own frequency (Weyl: ~20 interior eigenvalues below it), so the number of eigenpairs a
  //    patch needs -- hence the cost -- stays bounded (~50) however fine the mesh, and the
  //    descriptor does not change with the resolution.
  double max_energy_factor = 1.0;
  double max_energy_radius_factor = 8.0;
};

// The log-energy grid e_1 < ... < e_M and sigma (a standard deviation in log energy), shared
// by ALL patches of one shape so that their descriptors are comparable.
struct WaveKernelEnergies {
  Eigen::VectorXd log_energy;  // M values, uniformly spaced (log-spaced energies)
  double sigma = 0;            // std deviation of the Gaussian band filters, in log energy
  // exp(e_M + 4 sigma): an eigenvalue above it weighs < e^-8 = 3e-4 of its weight at the band
  // centre at every energy, so a spectrum may stop there (LaplaceSpectrumOptions::max_eigenvalue).
  double max_eigenvalue = 0;
};

// Grid: e_1 = log((1.8412 / r)^2), the first non-zero Neumann eigenvalue of a flat disk of
// radius r (the lowest frequency an r-disk carries, up to curvature: a curved cap of the same
// geodesic radius has less area and higher eigenvalues), to e_M = log(E_max) (see
// WaveKernelOptions), uniformly spaced; sigma = wks_variance * (e_M - e_1) / (M - 1) as in
// Aubry's code. radius: r in mesh units (> 0); mean_edge_length: h of the mesh (> 0). If
// E_max <= 2 E_1 (r below ~2.6 edge lengths: a disk without interior frequencies) E_max is
// raised to 2 E_1. Throws InvalidInputException on bad arguments.
WaveKernelEnergies wave_kernel_energies(double radius, double mean_edge_length,
                                        const WaveKernelOptions& options = {});

// The WKS of patch vertex `vertex` (0 <= vertex < n): M values, WKS_{e_i}(vertex). Eigenvalues
// <= 1e-8 * max|lambda| (the constant Neumann mode) are skipped. Non-negative.
Eigen::VectorXd wave_kernel_signature(const LaplaceSpectrum& spectrum, int vertex,
                                      const WaveKernelEnergies& energies);

// Eq. 11 for x = `center`: an n x M matrix whose row y is WKM_e(center, y) over the energies e
// (row `center` equals wave_kernel_signature(spectrum, center, energies)).
Eigen::MatrixXd wave_kernel_map(const LaplaceSpectrum& spectrum, int center,
                                const WaveKernelEnergies& energies);

// Scale-free distance between two WKS of the same energy grid, the relative L2 difference
//     d(a, b) = ||a - b|| / (||a|| + ||b||)        in [0, 1]   (0 if both are 0).
// d(c a, c b) = d(a, b): WKS values scale like 1 / (patch area) (phi is M-normalized), which
// differs between models (resolution, curvature), so an absolute tau (the paper's 1e-3 for
// the octopus, 1e-18 for the ballet) is model-specific while a tau on d is not. Bands weigh by
// their magnitude: at the centre of a disk only the (near-)radial eigenfunctions are large,
// the others vanish up to discretization noise. Aubry's per-energy relative difference
// sum |a_e - b_e| / (a_e + b_e) weighs those noise-level bands fully: on the arms_body tips it
// does not separate tips from other disks, while d does (tip-tip d <= 0.03, tip-other
// d >= 0.14 at r = 0.1 R; tests/kernels/test_wave_kernel.cpp checks a factor 10 and prints them).
double wave_kernel_signature_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace rsym
