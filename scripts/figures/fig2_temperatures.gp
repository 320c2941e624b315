## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
## T_H and T_V against Γ, both backends; the dashed lines are each backend's fitted Γ_c.
reset
set key top left
set output '{{figures}}/fig2_temperatures.png'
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
