# The toolkit's question on a reporting suite large enough to measure a 3-point effect (issue 18:
# size the suites for the effects). `hard_large` is the `hard` recipe with 36 scenes per type
# (504) and its own seed (scenarios/suites.cc), so its scenes are not `hard`'s. None / Sparse
# (Oracle) / the shipped grid planner, NR and R, with the at-fault collisions by type. Nothing is
# chosen here: every setting was chosen on `tune`.
name: hard_large
description: None / Sparse (Oracle) / Grid on the 504-scene hard_large suite, NR and R
suites: [hard_large]
modes: [nr, r]
diagnostics: closed_loop
baseline: None
variants:
  - {label: None, planner: unguided}
  - {label: Sparse (Oracle), planner: sparse_oracle}
  - {label: Grid, planner: grid}
