## The paper's two claims as maps (docs/CLAIMS.md): Gamma_c over the normal and tangential dissipation of
## each backend (top), and a measure of cluster stability below it (bottom): column `stability_column`
## (default 7, the immobile fraction at Gamma = 0.5; shaker reproduce sets 9, the largest cluster's share).
## Both Gamma_c maps share one colour scale, both stability maps another.
##   gnuplot -e "soft='soft_map.csv'; ed='ed_map.csv'; png='claims_maps.png'" scripts/figures/claims_maps.gp
## The tables are shaker reproduce's plots/soft_map.csv and plots/ed_map.csv (apps/reproduce_maps.cpp: first
## key, second key, Gamma_c, its error, then the cluster columns; column 7 is the immobile fraction at 0.5).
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
