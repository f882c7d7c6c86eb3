#pragma once
/// @file
/// @brief ParaView collection files (`.pvd`): the index of a time series of VTK files, each with
/// its simulated time, so that ParaView's time controls step through the run in seconds.
///
/// @code
///   <?xml version="1.0"?>
///   <VTKFile type="Collection" version="0.1">
///     <Collection>
///       <DataSet timestep="0.00012" group="" part="0" file="particles_0000.vtk"/>
///       ...
///     </Collection>
///   </VTKFile>
/// @endcode
///
/// File names are written as given (relative to the .pvd's directory, as ParaView resolves
/// them), with the XML special characters escaped; times in the shortest round-trip form
/// (number.hpp). Open the .pvd in ParaView (File > Open) instead of the VTK files themselves.

#include "rockdem/core/error.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/io/number.hpp"
#include "rockdem/io/xml.hpp"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rockdem::io {

/// @brief One file of a time series: its simulated time, s, and its name.
struct pvd_entry {
  double time = 0;
  std::string file;
};

/// @brief The text of a `.pvd` collection of `entries`, in the order given. The times must be
/// finite and strictly increasing and every file name non-empty, without control characters
/// (parameter_error otherwise, naming the entry): a time series has one file per instant.
inline std::string pvd_collection(const std::vector<pvd_entry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const pvd_entry& e = entries[k];
    const std::string which = "pvd entry " + std::to_string(k);
    if (!std::isfinite(e.time))
      throw parameter_error(which + ": time " + format_number(e.time) + " is not finite");
    if (k > 0 && !(e.time > entries[k - 1].time))
      throw parameter_error(which + ": time " + format_number(e.time) +
                            " s is not after the entry before (" +
                            format_number(entries[k - 1].time) + " s)");
    if (e.file.empty()) throw parameter_error(which + ": empty file name");
    for (const char c : e.file)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        throw parameter_error(which + ": file name '" + detail::printable(e.file) +
                              "' holds a control character");
    out += "    <DataSet timestep=\"";
    append_number(out, e.time);
    out += "\" group=\"\" part=\"0\" file=\"";
    out += detail::xml_escaped(e.file);
    out += "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

/// @brief Write pvd_collection(entries) to `path`, atomically (write_file_atomically).
inline void write_pvd(const std::filesystem::path& path, const std::vector<pvd_entry>& entries) {
  write_file_atomically(path, pvd_collection(entries));
}

/// @brief The name of frame `k` of a series: `stem` + "_" + k in four digits or more + ".vtk"
/// (particles_0000.vtk, particles_0001.vtk, ...), which ParaView also groups by itself.
inline std::string series_file_name(std::string_view stem, std::size_t k) {
  std::string digits = std::to_string(k);
  if (digits.size() < 4) digits.insert(0, 4 - digits.size(), '0');
  return std::string(stem) + "_" + digits + ".vtk";
}

}  // namespace rockdem::io
