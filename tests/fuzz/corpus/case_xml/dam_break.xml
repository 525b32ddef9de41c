<?xml version="1.0" encoding="UTF-8"?>
<!-- Dam break (Martin and Moyce 1952; Koshizuka and Oka 1996 style): a water column a = 0.3 m wide
     and 2a = 0.6 m high against the left wall of a 1.6 m long tank. Coarse by default (dp = 0.01 m:
     1800 fluid particles) so that a 2-core CPU runs 1 s of physical time in a few minutes; refine
     from the command line with: set particles.dp=0.005 (dp must divide 0.3 and 0.6). -->
<case name="dam_break" version="1">
  <description>Dam break, aspect ratio 2: column 0.3 m x 0.6 m in a 1.6 m x 1.0 m tank.</description>
  <!-- c0 = 20 sqrt(g H) is about 10 times the front speed 2 sqrt(g H) -->
  <constants g="9.81" rho0="1000" c0_coef="20"/>
  <particles dp="0.01"/>
  <!-- alpha = 0.1 (DualSPHysics' dam-break value) rather than the wave default 0.01: with 0.01 the
       front runs up to 17 % ahead of Koshizuka & Oka at T = 2.7; with 0.1 it stays within 7 %
       (measured at dp = 0.01, tests/integration/test_dam_break.py) -->
  <physics boundary="mdbc" eos="morris" visc_alpha="0.1"/>
  <geometry kind="dambreak" length="1.6" height="1.0" column_width="0.3" column_height="0.6"/>
  <run t_end="1.0" dt_out="0.02"/>
  <gauges>
    <gauge name="eta_x0.8" x="0.8" kind="eta"/>
    <gauge name="eta_x1.2" x="1.2" kind="eta"/>
  </gauges>
</case>
