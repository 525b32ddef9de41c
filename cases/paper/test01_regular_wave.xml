<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper test 1 (Yang et al. 2023, Tables 1 and 5), from /work/shared/reference/paper_cases.csv.
     Engine frame: bed at z = 0, still water at z = depth, x = 0 at the inlet interface.
     The flume is the paper's domain (12 m) followed by its damping zone (6 m): length 18 m,
     which reproduces the particle count of the paper's Table 4 (88,600 at dp = 0.02 for test 3). -->
<case name="test01_regular_wave" version="1">
  <description>Paper test 1: regular wave.</description>
  <constants g="9.81" rho0="1000" c0="77.5"/>
  <particles dp="0.02"/>
  <physics eos="morris" boundary="mdbc" visc_alpha="0.01" density_diffusion="fourtakas" delta="0.1" cfl="0.2"/>
  <geometry kind="flume" length="18" depth="0.66" height="1.32"/>
  <waves kind="regular" order="2" height="0.15" period="2"/>
  <!-- w = 0 in the inlet buffer, the paper's; gencase's default is w from continuity (docs/case-format.md) -->
  <open_boundary buffer_layers="8" inlet_heights="3" inlet_sections="3" inlet_vertical_velocity="zero"/>
  <!-- paper section 3.3: vertical only, beta 300 (Stokes drift / current) -->
  <damping x0="12" x1="18" beta="300" components="z"/>
  <run t_end="60" dt_out="0.05"/>
  <!-- mid-domain gauges; velocity at z/d = -1/2 (engine z = 0.33 m) -->
  <gauges>
    <gauge name="eta_mid" x="6" kind="eta"/>
    <gauge name="vel_mid" x="6" z="0.33" kind="velocity"/>
  </gauges>
</case>
