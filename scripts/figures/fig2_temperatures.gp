## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
reset
set key top left
set output '{{figures}}/fig2_temperatures.png'
set logscale y
set xlabel 'Gamma'
set ylabel 'temperature [cm^2/s^2]'
set title 'Fig. 2: T_H and T_V against Gamma'
plot S.'_sweep.dat' u 1:2:3 w yerrorlines t 'T_H soft', S.'_sweep.dat' u 1:4:5 w yerrorlines t 'T_V soft', E.'_sweep.dat' u 1:2:3 w yerrorlines t 'T_H ed', E.'_sweep.dat' u 1:4:5 w yerrorlines t 'T_V ed'
unset logscale y
