// Input checks for the theory functions (docs/theory.md). Each check throws
// granpack::InputError whose message names the parameter, its value and the
// allowed range, e.g. "phi = 1.2: must lie in (0, 1) [volume fraction]".
// The theory functions call these at their boundary, so the CLI and any
// other caller get the same messages (main() maps InputError to exit 2).
#pragma once

#include <string_view>

#include "core/material.h"

namespace granpack::theory {

// value finite and > 0.
void require_positive(std::string_view name, double value, std::string_view what = "");
// value finite and >= 0.
void require_non_negative(std::string_view name, double value, std::string_view what = "");
// value finite and < 0.
void require_negative(std::string_view name, double value, std::string_view what = "");
// value in the open interval (lo, hi).
void require_open_interval(std::string_view name, double value, double lo, double hi, std::string_view what = "");
// mu_g > 0, nu_g in (-1, 0.5), rho_g > 0, named as the CLI names them
// (mu_g, nu_g, rho_g).
void require_material(const Material& material);

}  // namespace granpack::theory
