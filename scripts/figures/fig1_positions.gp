## shaker reproduce: {{data}}, {{figures}}, {{tag}}, {{box}}, {{cycles}}, {{radius}} (R, m), {{window}}
## (immobile_window_cycles) and {{threshold}} (immobile_displacement, in R) are filled in by C++; edit the rest
## freely. Both views come from the point's positions once a cycle over the averaging window
## (TAG_layer_G.dat, TAG_traces_G.dat: apps/reproduce_figures.cpp).
## Left: the layer at the last traced cycle, each sphere a disc of radius R in the axes' units, coloured by
## what it did over the last window: in a cluster (at least 7 immobile spheres in contact), immobile alone, or
## mobile. Right: every sphere's position once a cycle, coloured by how far that sphere moved over the whole
## trace (log scale, in R): a gas smears in warm colours, a sphere that stays put is a dark dot.
reset
set terminal pngcairo size 1100,1000 font 'Sans,11'
set output '{{figures}}/fig1_positions_{{tag}}.png'
set multiplot layout 2,2 title 'Fig. 1 ({{tag}}): clusters over the last {{window}} cycles (left), positions once a cycle over {{cycles}} cycles (right)'
set size ratio -1
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set format x '%g'
set format y '%g'
set xtics scale 0.5
set ytics scale 0.5
mm(v) = 1000 * v
set xrange [0:mm({{box}})]
set yrange [0:mm({{box}})]
membership_colour(m) = m == 2 ? 0x08306b : (m == 1 ? 0x6baed6 : 0xf4a261)
set logscale cb
set cbrange [0.01:100]
set format cb '%g'
set cblabel 'displacement over the trace [R]'
set palette defined (0 '#08306b', 0.25 '#2171b5', 0.5 '#fdae6b', 1 '#a63603')
floor_R(d) = d > 0.01 ? d : 0.01
do for [g in '1.000 0.600'] {
  set title sprintf('Γ = %s', g)
  set key top right opaque font ',9'
  unset colorbox
  plot sprintf('{{data}}/{{tag}}_layer_%s.dat', g) u (mm($1)):(mm($2)):(mm({{radius}})):(membership_colour($3)) \
       w circles fill solid 1.0 noborder lc rgb variable notitle, \
       NaN w circles fill solid lc rgb '#08306b' t 'in a cluster (≥ 7)', \
       NaN w circles fill solid lc rgb '#6baed6' t 'immobile alone (< {{threshold}} R)', \
       NaN w circles fill solid lc rgb '#f4a261' t 'mobile'
  unset key
  set colorbox
  plot sprintf('{{data}}/{{tag}}_traces_%s.dat', g) u (mm($1)):(mm($2)):(floor_R($3)) w d lc palette
}
unset multiplot
unset logscale cb
