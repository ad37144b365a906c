// ParticleFile: particles as CSV (x_m,y_m,z_m,radius_m), one sphere per line, for loading beds
// generated elsewhere and for handing a settled bed to another code (LAMMPS/LIGGGHTS data format).
#pragma once
#include <string>

#include "core/Particles.hpp"

namespace gp {

// Appends the spheres of a CSV file; throws std::runtime_error naming the file and line on bad input.
void read_particle_csv(const std::string& path, double density, int material, Particles& p);
void write_particle_csv(const std::string& path, const Particles& p);
// LAMMPS/LIGGGHTS "atom_style granular" data file (id type diameter density x y z).
void write_lammps_data(const std::string& path, const Particles& p, const std::vector<double>& density);

}  // namespace gp
