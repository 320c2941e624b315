set terminal pngcairo size 900,650 font 'Sans,12'
set key top left
S = 'OUT/rq/plots/soft'
E = 'OUT/rq/plots/ed'
# Γ_c of each backend, marked on every figure against Γ.
soft_gc = 0.879799
ed_gc = 0.507451
# The paper's Γ_c = 0.763 and its experiment's 0.77 (grey, dotted and thin), on every figure against Γ: @mark_paper.
mark_paper = "set arrow 10 from 0.763, graph 0 to 0.763, graph 1 nohead dt 3 lc rgb 'gray40'; set arrow 11 from 0.77, graph 0 to 0.77, graph 1 nohead lw 0.5 lc rgb 'gray60'; set label 10 'paper 0.763, experiment 0.77' at 0.77, graph 0.04 left offset 0.5,0 tc rgb 'gray40' font ',9'"
reset
set key top left
set output 'OUT/rq/docs/figures/fig2_temperatures.png'
set logscale y
set format y '10^{%L}'
set xlabel 'Γ = A ω^2 / g'
set ylabel 'temperature [cm^2/s^2]'
set title 'Fig. 2: T_H and T_V against Γ (dashed: Γ_c of each backend)'
set arrow 1 from soft_gc, graph 0 to soft_gc, graph 1 nohead dt 2 lc rgb '#9400d3'
set arrow 2 from ed_gc, graph 0 to ed_gc, graph 1 nohead dt 2 lc rgb '#56b4e9'
@mark_paper
set label 1 sprintf('Γ_c soft %.3f', soft_gc) at soft_gc, graph 0.06 offset 0.5, 0 font ',10'
set label 2 sprintf('Γ_c ed %.3f', ed_gc) at ed_gc, graph 0.12 offset 0.5, 0 font ',10'
plot S.'_sweep.dat' u 1:2:3 w yerrorlines lc rgb '#9400d3' t 'T_H soft', \
     S.'_sweep.dat' u 1:4:5 w yerrorlines lc rgb '#009e73' t 'T_V soft', \
     E.'_sweep.dat' u 1:2:3 w yerrorlines lc rgb '#56b4e9' t 'T_H ed', \
     E.'_sweep.dat' u 1:4:5 w yerrorlines lc rgb '#e69f00' t 'T_V ed'
unset logscale y
unset arrow
unset label 10
unset label
set format y '%g'
reset
set key top left
set output 'OUT/rq/docs/figures/fig3_critical.png'
set xlabel 'Γ = A ω^2 / g'
set multiplot layout 1,2 title 'Fig. 3: T_H near Γ_c with the fit T_H = B (Γ − Γ_c); filled: the fitted points'
set xrange [0.4:1.3]
set yrange [0:*]
set ylabel 'T_H [cm^2/s^2]'
set samples 400
fs(x) = (x > 0.879799 && x < 1.1) ? 54.4778 * (x - 0.879799) : 1/0
fe(x) = (x > 0.507451 && x < 1.1) ? 143.61 * (x - 0.507451) : 1/0
in_s(g) = g >= 0.9 - 1e-9 && g <= 1.1 + 1e-9
in_e(g) = g >= 0.6 - 1e-9 && g <= 1.1 + 1e-9
set title 'soft'
set arrow 1 from soft_gc, graph 0 to soft_gc, graph 1 nohead dt 2
@mark_paper
plot S.'_sweep.dat' u 1:($1 <= 1.3 && in_s($1) ? $2 : 1/0):3 w yerrorbars pt 7 lc rgb '#9400d3' t 'T_H, fitted', \
     S.'_sweep.dat' u 1:($1 <= 1.3 && !in_s($1) ? $2 : 1/0):3 w yerrorbars pt 6 lc rgb '#9400d3' t 'T_H, not fitted', \
     fs(x) lw 2 lc rgb 'black' t 'fit, Γ_c = 0.88'
set title 'event-driven'
set arrow 1 from ed_gc, graph 0 to ed_gc, graph 1 nohead dt 2
@mark_paper
plot E.'_sweep.dat' u 1:($1 <= 1.3 && in_e($1) ? $2 : 1/0):3 w yerrorbars pt 5 lc rgb '#56b4e9' t 'T_H, fitted', \
     E.'_sweep.dat' u 1:($1 <= 1.3 && !in_e($1) ? $2 : 1/0):3 w yerrorbars pt 4 lc rgb '#56b4e9' t 'T_H, not fitted', \
     fe(x) lw 2 lc rgb 'black' t 'fit, Γ_c = 0.507'
unset arrow
unset label 10
unset multiplot
reset
set key bottom center font ',10'
set output 'OUT/rq/docs/figures/fig4_vx_distribution.png'
set logscale y
set format y '10^{%L}'
set yrange [1e-5:2]
set xrange [-6:6]
set xlabel 'v_x / v_{rms}'
set ylabel 'P(v_x / v_{rms})'
set title 'Fig. 4: horizontal velocity distribution; inset: κ against T_H/T_V'
set multiplot
plot S.'_vx_G6.dat' w l lw 2 lc rgb '#9400d3' t 'soft Γ = 6', S.'_vx_G0.8.dat' w l lw 2 lc rgb '#009e73' t 'soft Γ = 0.8', \
     S.'_vx_matched.dat' w l lw 2 lc rgb '#e69f00' t 'soft Γ = 0.9 (1.05 Γ_c)', \
     E.'_vx_G6.dat' w l dt 2 lw 2 lc rgb '#9400d3' t 'hard Γ = 6', E.'_vx_G0.8.dat' w l dt 2 lw 2 lc rgb '#009e73' t 'hard Γ = 0.8', \
     E.'_vx_matched.dat' w l dt 2 lw 2 lc rgb '#e69f00' t 'hard Γ = 0.6 (1.05 Γ_c)', \
     exp(-x*x/2)/sqrt(2*pi) lc rgb 'black' t 'Gaussian (κ = 3)', \
     exp(-sqrt(2)*abs(x))/sqrt(2) dt 3 lw 2 lc rgb 'black' t 'exponential (κ = 6)'
set origin 0.62,0.55
set size 0.36,0.36
unset logscale y
set format y '%g'
set autoscale
unset title
set xlabel 'T_H/T_V' font ',9'
set ylabel 'κ' font ',9'
set tics font ',8'
set key top right font ',8'
plot S.'_sweep.dat' u 8:6 w p pt 7 ps 0.6 lc rgb '#9400d3' t 'soft', E.'_sweep.dat' u 8:6 w p pt 5 ps 0.6 lc rgb '#56b4e9' t 'hard'
unset multiplot
set origin 0,0
set size 1,1
set tics font ',12'
set key top left
reset
set key top left
set output 'OUT/rq/docs/figures/fig5_vz_distribution.png'
set autoscale
set logscale y
set format y '10^{%L}'
set xlabel 'v_z [m/s]'
set ylabel 'P(v_z) [s/m]'
set title 'Fig. 5: vertical velocity distribution at Γ = 0.6 (clusters and gas)'
plot S.'_vz_G0.6.dat' w l lw 2 t 'soft', E.'_vz_G0.6.dat' w l lw 2 t 'hard'
unset logscale y
set format y '%g'
reset
set key top right
set output 'OUT/rq/docs/figures/fig6_P0.png'
set autoscale
set yrange [0:1]
set xlabel 'Γ = A ω^2 / g'
set ylabel 'P_0 (fraction moving with the plate)'
set title 'Fig. 6: fraction P_0 moving with the plate (dashed: Γ_c)'
set arrow 1 from soft_gc, graph 0 to soft_gc, graph 1 nohead dt 2 lc rgb '#9400d3'
set arrow 2 from ed_gc, graph 0 to ed_gc, graph 1 nohead dt 2 lc rgb '#56b4e9'
@mark_paper
plot S.'_sweep.dat' u 1:9:10 w yerrorlines lc rgb '#9400d3' t 'soft', E.'_sweep.dat' u 1:9:10 w yerrorlines lc rgb '#56b4e9' t 'hard'
unset arrow
unset label 10
reset
set terminal pngcairo size 1100,1000 font 'Sans,11'
set output 'OUT/rq/docs/figures/fig1_positions_soft.png'
set multiplot layout 2,2 title 'Fig. 1 (soft): clusters over the last 20 cycles (left), positions once a cycle over 40 cycles (right)'
set size ratio -1
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set format x '%g'
set format y '%g'
set xtics scale 0.5
set ytics scale 0.5
mm(v) = 1000 * v
set xrange [0:mm(0.0309978)]
set yrange [0:mm(0.0309978)]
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
  plot sprintf('OUT/rq/plots/soft_layer_%s.dat', g) u (mm($1)):(mm($2)):(mm(0.000595)):(membership_colour($3)) \
       w circles fill solid 1.0 noborder lc rgb variable notitle, \
       NaN w circles fill solid lc rgb '#08306b' t 'in a cluster (≥ 7)', \
       NaN w circles fill solid lc rgb '#6baed6' t 'immobile alone (< 0.25 R)', \
       NaN w circles fill solid lc rgb '#f4a261' t 'mobile'
  unset key
  set colorbox
  plot sprintf('OUT/rq/plots/soft_traces_%s.dat', g) u (mm($1)):(mm($2)):(floor_R($3)) w d lc palette
}
unset multiplot
unset logscale cb
reset
set terminal pngcairo size 1100,1000 font 'Sans,11'
set output 'OUT/rq/docs/figures/fig1_positions_ed.png'
set multiplot layout 2,2 title 'Fig. 1 (ed): clusters over the last 20 cycles (left), positions once a cycle over 40 cycles (right)'
set size ratio -1
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set format x '%g'
set format y '%g'
set xtics scale 0.5
set ytics scale 0.5
mm(v) = 1000 * v
set xrange [0:mm(0.0309978)]
set yrange [0:mm(0.0309978)]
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
  plot sprintf('OUT/rq/plots/ed_layer_%s.dat', g) u (mm($1)):(mm($2)):(mm(0.000595)):(membership_colour($3)) \
       w circles fill solid 1.0 noborder lc rgb variable notitle, \
       NaN w circles fill solid lc rgb '#08306b' t 'in a cluster (≥ 7)', \
       NaN w circles fill solid lc rgb '#6baed6' t 'immobile alone (< 0.25 R)', \
       NaN w circles fill solid lc rgb '#f4a261' t 'mobile'
  unset key
  set colorbox
  plot sprintf('OUT/rq/plots/ed_traces_%s.dat', g) u (mm($1)):(mm($2)):(floor_R($3)) w d lc palette
}
unset multiplot
unset logscale cb
reset
soft = 'OUT/rq/plots/soft_map.csv'
ed = 'OUT/rq/plots/ed_map.csv'
png = 'OUT/rq/docs/figures/claims_maps.png'
stability_column = 9
stability_label = 'largest cluster share at Γ = 0.5'
if (!exists("soft")) soft = 'soft_map.csv'
if (!exists("ed")) ed = 'ed_map.csv'
if (!exists("png")) png = 'claims_maps.png'
if (!exists("stability_column")) stability_column = 7
if (!exists("stability_label")) stability_label = 'immobile fraction at Γ = 0.5'
set terminal pngcairo size 1300,1000 font 'sans,11'
set output png
set datafile separator ','
set datafile missing 'nan'
set palette rgbformulae 33,13,10
set key off
set multiplot layout 2,2 title "The paper's claims: Γ_c (top) and cluster stability (bottom), N = 2000, ρ = 0.463, ν = 70 Hz"
set offsets graph 0.12, graph 0.12, graph 0.12, graph 0.12

set cbrange [0.4:1.0]
set cblabel 'Γ_c'
set title 'soft spheres: Γ_c(γ_n, γ_s)'
set xlabel 'normal dashpot per unit mass γ_n [s^{-1}]'
set ylabel 'tangential viscous friction γ_s [s^{-1}]'
plot soft skip 1 using 1:2:3 with points pt 5 ps 8 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.3f\n±%.3f', $3, $4)) with labels font 'sans,8'
set title 'hard spheres: Γ_c(e, β), β_{wall} = β'
set xlabel 'normal restitution e'
set ylabel 'tangential restitution β'
plot ed skip 1 using 1:2:3 with points pt 5 ps 8 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.3f\n±%.3f', $3, $4)) with labels font 'sans,8'

set cbrange [0:1]
set cblabel stability_label
set title 'soft spheres: '.stability_label
set xlabel 'normal dashpot per unit mass γ_n [s^{-1}]'
set ylabel 'tangential viscous friction γ_s [s^{-1}]'
plot soft skip 1 using 1:2:stability_column with points pt 5 ps 8 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.2f', column(stability_column))) with labels font 'sans,9'
set title 'hard spheres: '.stability_label
set xlabel 'normal restitution e'
set ylabel 'tangential restitution β'
plot ed skip 1 using 1:2:stability_column with points pt 5 ps 8 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.2f', column(stability_column))) with labels font 'sans,9'
unset multiplot
reset
dir = 'OUT/rq/plots'
png = 'OUT/rq/docs/figures/ramp_tau.png'
taus = '30'
cycles = 60
if (!exists("dir")) dir = 'reproduce/plots'
if (!exists("png")) png = dir . '/ramp_tau.png'
if (!exists("taus")) taus = '100 300 1000'
set terminal pngcairo size 1300,560 font 'sans,11'
set output png
set datafile separator ','
set multiplot layout 1,2 title 'T_H through the transition: the ramp at each τ and the quasi-static sweep (N = 2000, one seed)'
set logscale y
set format y '10^{%L}'
set xlabel 'Γ = A ω^2 / g'
set ylabel 'T_H [cm^2/s^2]'
set xrange [0.4:1.6]
set key left top
# The paper's Γ_c = 0.763 and its experiment's 0.77.
set arrow 10 from 0.763, graph 0 to 0.763, graph 1 nohead dt 3 lc rgb 'gray40'
set arrow 11 from 0.77, graph 0 to 0.77, graph 1 nohead lw 0.5 lc rgb 'gray60'
if (!exists("cycles")) cycles = 150
do for [b in 'soft ed'] {
  set title (b eq 'soft' ? 'soft spheres (paper γ_n = 200 s^{-1})' : 'hard spheres (e = 0.95, smooth)')
  plot for [t in taus] dir . '/ramp_' . b . '_tau' . t . '.csv' skip 1 u 1:($2 * 1e4) w l lw 1.5 title 'ramp, τ = ' . t . ' s', \
       dir . '/quasistatic_' . b . '.csv' skip 1 u 1:($2 * 1e4):($3 * 1e4) w yerrorbars pt 7 ps 0.8 lc rgb 'black' \
       title sprintf('quasi-static, %d cycles a point', cycles)
}
unset multiplot
