// Import of LAMMPS data files (write_data output, atom_style sphere).
#pragma once
#include <filesystem>

#include "io/io_error.hpp"
#include "io/records.hpp"

namespace granflow::io {

// Reads an atom_style sphere data file: header counts and box (cube in 3D,
// square in 2D, optional xy tilt = Lees-Edwards offset, xz = yz = 0), the
// Atoms section (id type diameter density x y z [ix iy iz]) and an optional
// Velocities section (id vx vy vz [wx wy wz]); other sections are skipped by
// their header counts. Particle k is the atom with the k-th smallest id.
// Positions are shifted so the box origin is 0 and not wrapped; radius =
// diameter / 2; species 0 = smaller radius; strain = xy / L; no Velocities
// section -> zero velocities. In 2D z is dropped (all z must be equal, vz = 0).
// Throws IoError naming the file and line.
InitialState read_lammps_data(const std::filesystem::path& file, int dimension);

}  // namespace granflow::io
