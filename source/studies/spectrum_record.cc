#include "spectrum_record.h"

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/string.hpp>

#include <sstream>

namespace sphfem
{
namespace
{
template <typename Archive>
void write_complex(Archive& archive, const std::complex<double>& value)
{
  const double re = value.real(), im = value.imag();
  archive << re << im;
}

template <typename Archive>
std::complex<double> read_complex(Archive& archive)
{
  double re, im;
  archive >> re >> im;
  return {re, im};
}

template <typename Archive>
std::size_t read_size(Archive& archive)
{
  std::size_t size;
  archive >> size;
  return size;
}

template <typename Archive>
void write_record(Archive& archive, const SpectrumRecord& record)
{
  {
    archive << record.label << record.description << record.base_label;
    archive << record.swept.size();
    for (const auto& [entry, value] : record.swept)
      archive << entry << value;

    const FrequencyRatioSpectrum& spectrum = record.spectrum;
    archive << spectrum.total_modes << spectrum.matched << spectrum.modes.size();
    for (const SpectrumMode& mode : spectrum.modes)
    {
      archive << mode.n;
      write_complex(archive, mode.lambda);
      archive << mode.omega_ratio << mode.mac << mode.spurious << mode.branch;
    }
    archive << spectrum.rigid_mode_lambdas.size();
    for (const auto& lambda : spectrum.rigid_mode_lambdas)
      write_complex(archive, lambda);
    archive << spectrum.eigenpair_of_mode.size();
    for (const unsigned int pair : spectrum.eigenpair_of_mode)
      archive << pair;

    const bool partial = record.highest.has_value();
    archive << partial;
    if (partial)
    {
      const HighestEigenvalue& highest = *record.highest;
      write_complex(archive, highest.value);
      archive << highest.error_bound << highest.upper_bound << highest.converged << highest.method
              << highest.is_upper_bound;
    }

    archive << record.mode_shape_files.size();
    for (const ResultFile& file : record.mode_shape_files)
      archive << file.name << file.content;
    archive << record.reference_matches.size();
    for (const ReferenceMatch& match : record.reference_matches)
      archive << match.reference_mode << match.n << match.omega_ratio << match.mac;
  }
}

template <typename Archive>
SpectrumRecord
read_record(Archive& archive, const double wave_speed, const double lowest_wavenumber)
{
  SpectrumRecord record;
  archive >> record.label >> record.description >> record.base_label;
  record.swept.resize(read_size(archive));
  for (auto& [entry, value] : record.swept)
    archive >> entry >> value;

  FrequencyRatioSpectrum& spectrum = record.spectrum;
  archive >> spectrum.total_modes >> spectrum.matched;
  spectrum.modes.resize(read_size(archive));
  for (SpectrumMode& mode : spectrum.modes)
  {
    archive >> mode.n;
    mode.lambda = read_complex(archive);
    archive >> mode.omega_ratio >> mode.mac >> mode.spurious >> mode.branch;
  }
  spectrum.rigid_mode_lambdas.resize(read_size(archive));
  for (auto& lambda : spectrum.rigid_mode_lambdas)
    lambda = read_complex(archive);
  spectrum.eigenpair_of_mode.resize(read_size(archive));
  for (unsigned int& pair : spectrum.eigenpair_of_mode)
    archive >> pair;

  bool partial;
  archive >> partial;
  if (partial)
  {
    HighestEigenvalue highest;
    highest.value = read_complex(archive);
    archive >> highest.error_bound >> highest.upper_bound >> highest.converged >> highest.method >>
        highest.is_upper_bound;
    record.highest = highest;
  }

  record.mode_shape_files.resize(read_size(archive));
  for (ResultFile& file : record.mode_shape_files)
    archive >> file.name >> file.content;
  record.reference_matches.resize(read_size(archive));
  for (ReferenceMatch& match : record.reference_matches)
    archive >> match.reference_mode >> match.n >> match.omega_ratio >> match.mac;
  record.figures = figures_of(record, wave_speed, lowest_wavenumber);
  return record;
}
} // namespace

std::string pack_configuration_result(const ConfigurationResult& result)
{
  std::ostringstream bytes;
  {
    boost::archive::binary_oarchive archive(bytes);
    const bool computed = result.record.has_value();
    archive << computed;
    if (computed)
      write_record(archive, *result.record);
    archive << result.skipped << result.times.size();
    for (const auto& [stage, seconds] : result.times)
      archive << stage << seconds;
  }
  return bytes.str();
}

ConfigurationResult unpack_configuration_result(const std::string& bytes,
                                                const double wave_speed,
                                                const double lowest_wavenumber)
{
  std::istringstream in(bytes);
  boost::archive::binary_iarchive archive(in);
  ConfigurationResult result;
  bool computed;
  archive >> computed;
  if (computed)
    result.record = read_record(archive, wave_speed, lowest_wavenumber);
  archive >> result.skipped;
  const std::size_t n_times = read_size(archive);
  for (std::size_t k = 0; k < n_times; ++k)
  {
    std::string stage;
    double seconds;
    archive >> stage >> seconds;
    result.times[stage] = seconds;
  }
  return result;
}
} // namespace sphfem
