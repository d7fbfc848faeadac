// The rigid contact network of a packing, shared by the static linear
// response and the vibrational modes (docs/linear_response.md §5): the
// contacts linearised with tangential stiffness alpha k_t (R xi)^(1/2) / 2
// (fresh springs), and the grains removed as rattlers (the coordination
// rule, then, with rotations in 3D and `remove_rolling`, grains with two
// contacts that are not antiparallel), repeatedly until no grain changes.
// A grain on two contacts in 3D has one motion that moves neither contact
// point: the rotation phi = a about a = (o_1 - o_2) / |o_1 - o_2| (o_k its
// outward normals), with the translation u = -a x o_1 (a spin about n when
// they are antiparallel). With fresh springs such a grain carries no
// force unless its contacts are antiparallel, so it is removed; in a
// packing held by friction it is a loaded strut between its neighbours
// (its tangential forces balance it), so it stays, and its one free motion
// is named (`rolling_modes`) for the response to pin.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/system.h"
#include "measure/contacts.h"
#include "response/stiffness.h"

namespace granpack {

struct ContactNetwork {
  int dim = 3;
  double alpha = 0.0;
  bool rotations = false;  // alpha > 0: the grains' rotations are degrees of freedom
  std::vector<ContactRecord> records;     // every contact of the state
  std::vector<ContactStiffness> contacts; // every contact, linearised
  std::vector<ContactStiffness> kept;     // contacts whose two grains stay in the network
  std::vector<bool> removed;              // per grain
  std::size_t rattlers = 0;               // removed by the coordination rule
  std::size_t rolling = 0;                // removed as rolling (3D, rotations)
  std::string rattler_rule;
  // Grains kept with exactly two antiparallel contacts (3D, rotations): the
  // axis of the spin that no contact resists.
  std::vector<std::pair<std::uint32_t, Vec3>> spin_axes;
  // Without remove_rolling: the grains kept with two contacts that are not
  // antiparallel, and their free motion (u, phi = R theta), unit phi.
  struct RollingMode {
    std::uint32_t grain;
    Vec3 translation, rotation;
  };
  std::vector<RollingMode> rolling_modes;
  std::size_t network_grains() const;
};

// The tangential stiffness scale of a linearised network: `alpha` if given,
// else the law's (0 without a tangential part); InputError, naming `use`,
// outside [0, 1] or where alpha > 0 and the law has no k_t.
double network_alpha(const ContactLaw& law, std::optional<double> alpha, const char* use);

// alpha in [0, 1] (network_alpha); two contacts count as
// antiparallel when |n_1 + n_2| < antiparallel_tolerance.
ContactNetwork contact_network(const System& system, double alpha, double antiparallel_tolerance, bool remove_rolling = true);

}  // namespace granpack
