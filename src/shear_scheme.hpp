// How a sheared MD run moves its particles: the exact SLLOD equations of
// motion, or the seed code's affine remap (x shifted by dgamma y every step).
// In the engine so that the config (shear.scheme) and the MD system share it.
#pragma once

namespace granflow {

enum class ShearScheme { sllod, affine_remap };

}  // namespace granflow
