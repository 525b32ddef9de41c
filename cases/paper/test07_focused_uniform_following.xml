<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper test 7 (Yang et al. 2023, Tables 1 and 5), from /work/shared/reference/paper_cases.csv.
     Engine frame: bed at z = 0, still water at z = depth, x = 0 at the inlet interface.
     The flume is the paper's domain (11 m) followed by its damping zone (11 m): length 22 m,
     which reproduces the particle count of the paper's Table 4 (88,600 at dp = 0.02 for test 3). -->
<case name="test07_focused_uniform_following" version="1">
  <description>Paper test 7: focused uniform following.</description>
  <constants g="9.81" rho0="1000" c0="109.6"/>
  <particles dp="0.02"/>
  <!-- free-slip bed (visc_boundary_factor 0): the theory's uniform current is inviscid; a no-slip bed
       drags it to a 44 % deficit at the bed within 8 s (test 4a, dp 0.05; docs/validation.md) -->
  <physics eos="morris" boundary="mdbc" visc_alpha="0.01" density_diffusion="fourtakas" delta="0.1" cfl="0.2"
           visc_boundary_factor="0"/>
  <geometry kind="flume" length="22" depth="1.5" height="3"/>
  <waves kind="focused" spectrum="jonswap" gamma="3.3" focus_amplitude="0.05" tp="3" x_focus="5.5" t_focus="16"/>
  <current kind="uniform" surface_velocity="0.10"/>
  <!-- w = 0 in the inlet buffer, the paper's; gencase's default is w from continuity (docs/case-format.md) -->
  <open_boundary buffer_layers="8" inlet_heights="3" inlet_sections="3" inlet_vertical_velocity="zero"/>
  <!-- paper section 3.3: vertical only, beta 300 (Stokes drift / current) -->
  <damping x0="11" x1="22" beta="300" components="z"/>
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
