#include <sphfem/particles/mirror_particles.h>

#include <sphfem/core/sparse_row_builder.h>

namespace sphfem
{
namespace
{
/// The image of p across face f of the box: its reflection, or where the direction is
/// periodic its translate to beyond the opposite face.
template <int dim>
dealii::Point<dim> image(dealii::Point<dim> p,
                         const unsigned int face,
                         const std::array<double, dim>& edge_lengths,
                         const bool periodic)
{
  const unsigned int k = face / 2;
  if (periodic)
    p[k] += face % 2 == 0 ? edge_lengths[k] : -edge_lengths[k];
  else
    p[k] = face % 2 == 0 ? -p[k] : 2 * edge_lengths[k] - p[k];
  return p;
}
} // namespace

template <int dim>
MirrorExtension<dim>::MirrorExtension(const ParticleSet<dim>& real,
                                      const std::array<double, dim>& edge_lengths_,
                                      const std::array<double, 2 * dim>& face_sign_,
                                      const double layer,
                                      const std::array<bool, dim>& periodic_,
                                      const unsigned int mirrored_faces)
  : extended(real)
  , n_real_particles(real.size())
  , edge_lengths(edge_lengths_)
  , face_sign(face_sign_)
  , periodic(periodic_)
{
  for (unsigned int k = 0; k < dim; ++k)
    AssertThrow(!periodic[k] || layer < edge_lengths[k],
                dealii::ExcMessage("a periodic image reaches across the box only once: the "
                                   "layer must be shorter than the edge"));
  int n_choices = 1; // per axis: no reflection, across the lower face, across the upper face
  for (unsigned int k = 0; k < dim; ++k)
    n_choices *= 3;
  for (unsigned int i = 0; i < n_real_particles; ++i)
    for (int choice = 1; choice < n_choices; ++choice)
    {
      dealii::Point<dim> position = real.position[i];
      unsigned int faces = 0;
      double product = 1.0;
      bool within = true;
      for (int k = 0, rest = choice; k < static_cast<int>(dim) && within; ++k, rest /= 3)
      {
        if (rest % 3 == 0)
          continue;
        const unsigned int face = 2 * k + (rest % 3 == 1 ? 0 : 1);
        const double distance =
            face % 2 == 0 ? real.position[i][k] : edge_lengths[k] - real.position[i][k];
        if (periodic[k])
          // The particles on a lower periodic face have their images on the upper one.
          within = distance < layer;
        else
          // A particle on the face is its own mirror image.
          within = (mirrored_faces & (1u << face)) && distance > 1e-12 * edge_lengths[k] &&
                   distance < layer;
        position = image<dim>(position, face, edge_lengths, periodic[k]);
        faces |= 1u << face;
        if (!periodic[k])
          product *= face_sign[face];
      }
      if (!within)
        continue;
      extended.position.push_back(position);
      extended.volume.push_back(real.volume[i]);
      extended.smoothing_length.push_back(real.smoothing_length[i]);
      extended.faces.push_back(0);
      if (!extended.normals.empty())
        extended.normals.emplace_back();
      source.push_back(i);
      sign.push_back(product);
      reflected_faces.push_back(faces);
    }
  // A set may have ghosts of its own (another rank's particles).
  extended.ghost.resize(n_real_particles, false);
  extended.ghost.resize(extended.size(), true);
}

template <int dim>
void MirrorExtension<dim>::fold(const dealii::SparseMatrix<double>& on_extended,
                                dealii::SparsityPattern& pattern,
                                dealii::SparseMatrix<double>& folded) const
{
  fold(on_extended, face_sign, pattern, folded);
}

template <int dim>
void MirrorExtension<dim>::fold(const dealii::SparseMatrix<double>& on_extended,
                                const std::array<double, 2 * dim>& other_face_sign,
                                dealii::SparsityPattern& pattern,
                                dealii::SparseMatrix<double>& folded) const
{
  build_matrix(folded_rows(on_extended, other_face_sign), pattern, folded);
}

template <int dim>
void MirrorExtension<dim>::fold_onto(const dealii::SparseMatrix<double>& on_extended,
                                     const std::array<double, 2 * dim>& other_face_sign,
                                     const dealii::SparsityPattern& pattern,
                                     dealii::SparseMatrix<double>& folded) const
{
  folded.reinit(pattern);
  copy_values(folded_rows(on_extended, other_face_sign), folded);
}

template <int dim>
SortedRows
MirrorExtension<dim>::folded_rows(const dealii::SparseMatrix<double>& on_extended,
                                  const std::array<double, 2 * dim>& other_face_sign) const
{
  std::vector<double> ghost_sign(source.size());
  for (unsigned int g = 0; g < source.size(); ++g)
    ghost_sign[g] = sign_of(n_real_particles + g, other_face_sign);
  // Each row's entries summed into their sources' columns in the order of the row, as adding
  // them one by one to a zero matrix would.
  RowAccumulator row(n_real_particles);
  SortedRows rows;
  rows.n_columns = n_real_particles;
  for (unsigned int i = 0; i < n_real_particles; ++i)
  {
    for (auto entry = on_extended.begin(i); entry != on_extended.end(i); ++entry)
    {
      const unsigned int j = entry->column();
      row.add(source_of(j),
              (j < n_real_particles ? 1.0 : ghost_sign[j - n_real_particles]) * entry->value());
    }
    row.end_row(rows);
  }
  return rows;
}

template <int dim>
double MirrorExtension<dim>::sign_of(const unsigned int i,
                                     const std::array<double, 2 * dim>& other_face_sign) const
{
  double product = 1.0;
  if (i >= n_real_particles)
    for (unsigned int face = 0; face < 2 * dim; ++face)
      if ((reflected_faces[i - n_real_particles] & (1u << face)) && !periodic[face / 2])
        product *= other_face_sign[face];
  return product;
}

template <int dim>
dealii::Vector<double> MirrorExtension<dim>::extend(const dealii::Vector<double>& real_values) const
{
  dealii::Vector<double> values(extended.size());
  for (unsigned int i = 0; i < n_real_particles; ++i)
    values[i] = real_values[i];
  for (unsigned int g = 0; g < source.size(); ++g)
    values[n_real_particles + g] = sign[g] * real_values[source[g]];
  return values;
}

template <int dim>
dealii::Vector<double> MirrorExtension<dim>::ghost_offsets(
    const std::function<double(unsigned int, const dealii::Point<dim>&)>& offset) const
{
  dealii::Vector<double> values(extended.size());
  for (unsigned int g = 0; g < source.size(); ++g)
  {
    dealii::Point<dim> p = extended.position[source[g]];
    double constant = 0.0;
    for (unsigned int face = 0; face < 2 * dim; ++face)
      if (reflected_faces[g] & (1u << face))
      {
        const bool translated = periodic[face / 2];
        if (!translated)
          constant = face_sign[face] * constant + offset(face, p);
        p = image<dim>(p, face, edge_lengths, translated);
      }
    values[n_real_particles + g] = constant;
  }
  return values;
}

template class MirrorExtension<1>;
template class MirrorExtension<2>;
template class MirrorExtension<3>;
} // namespace sphfem
