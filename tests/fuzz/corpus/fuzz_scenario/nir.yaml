# Like default.yaml, at night, lit only by the vehicle's near-infrared lamps.
duration_s: 20
lighting: nir
