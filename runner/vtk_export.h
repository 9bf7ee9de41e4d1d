#pragma once
// VTK files of a point's snapshots, for tools that do not read XDMF (issue 8): per frame k a
// legacy binary VTK file (version 3.0, big-endian, POLYDATA) for the particles (VERTICES with
// their point data), one for the rods (LINES on the particle positions, with cell data) and one
// per rigid body (POLYGONS), plus snapshots.pvd, a ParaView collection listing them with their
// times.
#include <string>
#include <vector>

namespace demcal::runner {

struct VtkExportSummary {
  std::size_t frames = 0;
  std::vector<std::string> files;  // written, relative to the folder
};

// Writes into `folder` (created when missing). Returns "" or the error message.
std::string export_vtk(const std::string& h5_path, const std::string& folder, VtkExportSummary* summary);

}  // namespace demcal::runner
