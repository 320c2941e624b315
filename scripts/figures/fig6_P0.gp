## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
## The fraction P_0 of spheres moving with the plate against Γ; the dashed lines are each backend's Γ_c.
reset
set key top right
set output '{{figures}}/fig6_P0.png'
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
