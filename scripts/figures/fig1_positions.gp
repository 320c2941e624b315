## shaker reproduce: {{data}}, {{figures}}, {{tag}}, {{box}} and {{cycles}} are filled in by C++; edit the rest freely.
reset
set terminal pngcairo size 1000,1000 font 'Sans,11'
set output '{{figures}}/fig1_positions_{{tag}}.png'
set multiplot layout 2,2 title 'Fig. 1 ({{tag}}): positions, instantaneous (left) and over {{cycles}} cycles (right)'
set size ratio -1
unset key
set xrange [0:{{box}}]
set yrange [0:{{box}}]
set xlabel 'x [m]'
set ylabel 'y [m]'
set datafile separator whitespace
set title 'Gamma = 1.000'
plot '{{data}}/{{tag}}_point_1.000.xyz' every ::2 u 2:3 w p pt 7 ps 0.35
set datafile separator ','
plot '{{data}}/{{tag}}_point_1.000.csv' every ::1 u 2:3 w d
set datafile separator whitespace
set title 'Gamma = 0.600'
plot '{{data}}/{{tag}}_point_0.600.xyz' every ::2 u 2:3 w p pt 7 ps 0.35
set datafile separator ','
plot '{{data}}/{{tag}}_point_0.600.csv' every ::1 u 2:3 w d
set datafile separator whitespace
unset multiplot
