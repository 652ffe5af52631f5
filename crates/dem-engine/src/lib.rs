//! Particles, broad phase, integrator and walls: the DEM engine (grows in issue 3).
