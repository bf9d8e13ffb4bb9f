# Like default.yaml, at night without vehicle lamps: street lamps only.
duration_s: 20
lighting: unlit
