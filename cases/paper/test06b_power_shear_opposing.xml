<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper test 6b (Yang et al. 2023, Tables 1 and 5), from /work/shared/reference/paper_cases.csv.
     Engine frame: bed at z = 0, still water at z = depth, x = 0 at the inlet interface.
     The flume is the paper's domain (11 m) followed by its damping zone (0 m): length 11 m,
     which reproduces the particle count of the paper's Table 4 (88,600 at dp = 0.02 for test 3). -->
<case name="test06b_power_shear_opposing" version="1">
  <description>Paper test 6b: power shear opposing.</description>
  <constants g="9.81" rho0="1000" c0="109.6"/>
  <particles dp="0.02"/>
  <!-- alpha 0.0025 (the paper's 0.01), the pressure reference carried through the surface and a bed at a
       tenth of the viscosity (visc_boundary_factor 0.1, a partial slip): at dp 0.02 the no-slip bed slows the
       1/3 power law's bed row by 11-15 % of U_s; with these, Fig. 15's 3 % at every section (calibrated at
       dp 0.02; docs/validation.md section 4, bullet "The power law's bed row, measured") -->
  <physics eos="morris" boundary="mdbc" visc_alpha="0.0025" visc_boundary_factor="0.1" density_diffusion="fourtakas"
           delta="0.1" cfl="0.2" pressure_reference="surface"/>
  <geometry kind="flume" length="11" depth="1.5" height="3"/>
  <current kind="power" surface_velocity="-0.09" exponent="0.3333333333333333"/>
  <!-- inlet_model auto: the theory at every buffer row for the power law (a 3-height parabola misses
       it by 9.3 %, docs/theory.md) -->
  <!-- w = 0 in the inlet buffer, the paper's; gencase's default is w from continuity (docs/case-format.md) -->
  <open_boundary buffer_layers="8" inlet_model="auto" inlet_sections="3" inlet_vertical_velocity="zero"/>
  <run t_end="32" dt_out="0.05"/>
  <!-- mid-domain gauges; velocity at z/d = -1/3 (engine z = 1 m) -->
  <gauges>
    <gauge name="eta_mid" x="5.5" kind="eta"/>
    <gauge name="vel_mid" x="5.5" z="1" kind="velocity"/>
    <gauge name="eta_x0.2" x="0.2" kind="eta"/>
    <gauge name="eta_x3" x="3" kind="eta"/>
    <gauge name="eta_x8" x="8" kind="eta"/>
    <gauge name="eta_x10.8" x="10.8" kind="eta"/>
  </gauges>
</case>
