#pragma once

#include <sphfem/core/result_file.h>
#include <sphfem/studies/spectrum_digest.h>

#include <string>
#include <vector>

namespace sphfem
{
/// The atlas of the swept spectra: spectrum-atlas.csv, spectrum-atlas.gp (omega_h / omega as a
/// colour map over n / N and the values of each sweep's first entry, one panel per base label
/// and values of its other entries, every panel on one colour scale) and
/// spectrum-atlas-counts.gp (the complex, negative-real, near-zero and, if `matched`, spurious
/// modes per configuration, as fractions of N, on the same rows). The configurations of
/// `baseline_label` (a label in `Methods`, swept or not; empty: none) are not panels of their
/// own: each panel gets the baseline with its number of modes as a marked row at the bottom.
/// Empty if no configuration other than the baseline's is swept.
std::vector<ResultFile> spectrum_atlas(const std::vector<SpectrumDigest>& digests,
                                       const std::string& baseline_label,
                                       bool matched);
} // namespace sphfem
