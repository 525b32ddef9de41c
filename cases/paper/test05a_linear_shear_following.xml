<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper test 5a (Yang et al. 2023, Tables 1 and 5), from /work/shared/reference/paper_cases.csv.
     Engine frame: bed at z = 0, still water at z = depth, x = 0 at the inlet interface.
     The flume is the paper's domain (11 m) followed by its damping zone (0 m): length 11 m,
     which reproduces the particle count of the paper's Table 4 (88,600 at dp = 0.02 for test 3). -->
<case name="test05a_linear_shear_following" version="1">
  <description>Paper test 5a: linear shear following.</description>
  <constants g="9.81" rho0="1000" c0="109.6"/>
  <particles dp="0.02"/>
  <!-- the pressure reference carried through the surface: at dp 0.02 the top rows otherwise lock (-9 % of
       U_s at z = 0.95 d); alpha 0.001 (the paper's 0.01): the stress-free surface diffuses the shear away
       from the top row as sqrt(nu t), so over the paper's 32 s alpha 0.0025 leaves it 3.8 % off and 0.001
       2.1 % (Fig. 15's 3 % at every section; docs/validation.md section 4, bullet "The paper's 32 s") -->
  <physics eos="morris" boundary="mdbc" visc_alpha="0.001" density_diffusion="fourtakas" delta="0.1" cfl="0.2"
           pressure_reference="surface"/>
  <geometry kind="flume" length="11" depth="1.5" height="3"/>
  <current kind="linear" surface_velocity="0.15"/>
  <!-- w = 0 in the inlet buffer, the paper's; gencase's default is w from continuity (docs/case-format.md) -->
  <open_boundary buffer_layers="8" inlet_heights="3" inlet_sections="3" inlet_vertical_velocity="zero"/>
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
