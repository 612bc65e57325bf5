#pragma once

#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/particles/particle_set.h>

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <functional>
#include <vector>

namespace sphfem
{
/// The particles of a box extended by ghost particles (formulas section 4), the classical SPH
/// boundary treatment (Libersky and Petschek 1991; Randles and Libersky 1996; Morris et al.
/// 1997): every particle within `layer` of a face is reflected across it (and across two or
/// three faces near an edge or a corner), and a ghost carries its source's value times the sign
/// of the faces it was reflected across, -1 where u = 0 (a fixed face: the odd extension), +1
/// where the normal derivative vanishes (a free face: the even one). A particle on a face is its
/// own image and has no ghost across it. An operator assembled on the extended set and folded
/// onto the real particles is the operator applied to the extended field; with `layer` two
/// supports wide the ghosts that a real particle sees have complete neighbourhoods themselves,
/// so that an iterated operator (div grad) folds correctly too. In a periodic direction the
/// ghosts are the particles within `layer` of one face translated by the edge to beyond the
/// other, with the sign +1: the periodic images.
template <int dim>
class MirrorExtension
{
public:
  /// `face_sign[f]` is -1 or +1 for face f of the box [0, L_1] x ... x [0, L_d]; the
  /// directions with `periodic[k]` have images instead (`layer` shorter than their edge), and
  /// the other faces have mirror ghosts where bit f of `mirrored_faces` is set.
  MirrorExtension(const ParticleSet<dim>& real,
                  const std::array<double, dim>& edge_lengths,
                  const std::array<double, 2 * dim>& face_sign,
                  double layer,
                  const std::array<bool, dim>& periodic = {},
                  unsigned int mirrored_faces = ~0u);

  /// The real particles, with their indices, followed by the ghosts (volume and smoothing
  /// length of their source, on no face).
  const ParticleSet<dim>& particles() const { return extended; }
  unsigned int n_real() const { return n_real_particles; }
  unsigned int n_ghosts() const { return source.size(); }

  /// The rows of the real particles of `on_extended`, each ghost's column added to its
  /// source's with the ghost's sign; `pattern` receives the sparsity of the result.
  void fold(const dealii::SparseMatrix<double>& on_extended,
            dealii::SparsityPattern& pattern,
            dealii::SparseMatrix<double>& folded) const;
  /// The same with the ghosts' signs taken from `other_face_sign` in place of the extension's
  /// own: the components of a displacement are mirrored with signs of their own, and so are
  /// the components of its stress.
  void fold(const dealii::SparseMatrix<double>& on_extended,
            const std::array<double, 2 * dim>& other_face_sign,
            dealii::SparsityPattern& pattern,
            dealii::SparseMatrix<double>& folded) const;
  /// The same onto `pattern`, which a fold of a matrix on the same pattern as `on_extended`
  /// built: the folded pattern depends on the columns alone, so operators that share theirs
  /// need it built once.
  void fold_onto(const dealii::SparseMatrix<double>& on_extended,
                 const std::array<double, 2 * dim>& other_face_sign,
                 const dealii::SparsityPattern& pattern,
                 dealii::SparseMatrix<double>& folded) const;

  /// The real particle that particle i of the extension is (i itself) or images.
  unsigned int source_of(const unsigned int i) const
  {
    return i < n_real_particles ? i : source[i - n_real_particles];
  }
  /// The sign particle i of the extension carries with the faces' signs `face_sign`: 1 for a
  /// real one, for a ghost the product of the signs of the faces it was reflected across
  /// (periodic images carry +1).
  double sign_of(unsigned int i, const std::array<double, 2 * dim>& face_sign) const;
  /// The values at every particle of the extension for `real_values` at the real particles:
  /// the real ones, and each ghost's source's times the ghost's sign.
  dealii::Vector<double> extend(const dealii::Vector<double>& real_values) const;

  /// The ghosts' values for u = 0 at the real particles when a reflection across face f of a
  /// point p adds `offset(f, p)` to the reflected value (2 g at the foot of p for Dirichlet data
  /// g, 2 d g_n for Neumann data g_n at distance d), reflections across several faces applied
  /// in increasing face order: the affine part of the extension, zero at the real particles.
  dealii::Vector<double>
  ghost_offsets(const std::function<double(unsigned int, const dealii::Point<dim>&)>& offset) const;

private:
  /// The rows of fold(): each ghost's column added to its source's with its sign from
  /// `other_face_sign`, in the order of the row.
  SortedRows folded_rows(const dealii::SparseMatrix<double>& on_extended,
                         const std::array<double, 2 * dim>& other_face_sign) const;

  ParticleSet<dim> extended;
  unsigned int n_real_particles;
  std::array<double, dim> edge_lengths;
  std::array<double, 2 * dim> face_sign;
  std::array<bool, dim> periodic;
  /// Per ghost: its source, its sign, and the faces it was imaged across (bit f).
  std::vector<unsigned int> source;
  std::vector<double> sign;
  std::vector<unsigned int> reflected_faces;
};
} // namespace sphfem
