## shaker reproduce: {{data}}, {{figures}}, {{tag}}, {{box}}, {{cycles}}, {{radius}} (R, m) and {{slow_speed}}
## (m/s, below which a sphere counts as slow) are filled in by C++; edit the rest freely.
## Left: the layer at the end of the averaging, each sphere a disc of radius R in the axes' units, coloured by its
## horizontal speed (log scale): blues below the slow threshold, oranges above it. Right: every sphere's position
## once per cycle over the averaging window, as in the paper's Fig. 1: a gas smears, a cluster stays put.
## The state files are extended XYZ: species, id, x, y, z, radius, vx, vy, ... (columns 3, 4, 6, 7, 8).
reset
set terminal pngcairo size 1100,1000 font 'Sans,11'
set output '{{figures}}/fig1_positions_{{tag}}.png'
set multiplot layout 2,2 title 'Fig. 1 ({{tag}}): the layer, discs to scale (left), and positions once a cycle over {{cycles}} cycles (right)'
set size ratio -1
unset key
set xrange [0:{{box}}]
set yrange [0:{{box}}]
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set format x '%g'
set format y '%g'
set xtics scale 0.5
set ytics scale 0.5
mm(v) = 1000 * v
set xrange [0:mm({{box}})]
set yrange [0:mm({{box}})]
set logscale cb
set cbrange [1e-5:1e-1]
set format cb '10^{%L}'
set cblabel 'horizontal speed [m/s]'
set cbtics add ('slow' {{slow_speed}})
# The threshold's place on the log colour axis [1e-5, 1e-1]: blues below it, oranges above.
t = (log10({{slow_speed}}) + 5) / 4
set palette defined (0 '#08306b', t '#6baed6', t + 0.002 '#fdd0a2', 1 '#a63603')
speed(vx, vy) = sqrt(vx**2 + vy**2) > 1e-5 ? sqrt(vx**2 + vy**2) : 1e-5
do for [g in '1.000 0.600'] {
  set datafile separator whitespace
  set title sprintf('Γ = %s', g)
  set colorbox
  plot sprintf('{{data}}/{{tag}}_point_%s.xyz', g) every ::2 u (mm($3)):(mm($4)):(mm($6)):(speed($7, $8)) \
       w circles fill solid 1.0 noborder lc palette
  unset colorbox
  set datafile separator ','
  plot sprintf('{{data}}/{{tag}}_point_%s.csv', g) every ::1 u (mm($2)):(mm($3)) w d lc rgb '#303090'
}
unset multiplot
