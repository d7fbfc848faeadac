// Mean-field estimates of a jammed packing of grains of mean radius R: the
// pressure at a mean half overlap xi,
//   3D: p = Z phi F(xi) / (4 pi R^2),   2D: p = Z phi F(xi) / (2 pi R),
// with F the law's normal force (contact/pair_kernel.h normal_elastic, on
// equal grains: reduced radius R), Z = 2D (isostatic) and phi at random
// close packing (0.64; 0.84 in 2D); and its inverse. Used where a protocol
// needs the load at a given overlap (the preparation's quench) and where a
// request is checked against the model's validity (workflow/prepare_job.h).
#pragma once

#include "contact/contact_law.h"

namespace granpack {

double jammed_pressure(const ContactLaw& law, double R, double xi, int dim);

// The mean half overlap at pressure p (F grows as xi^b: 3/2 for Hertz).
double jammed_mean_overlap(const ContactLaw& law, double R, double p, int dim);

}  // namespace granpack
