set terminal pngcairo size 1300,560 font 'sans,11'
set output 'OUT/pd/phase_diagram.png'
set datafile separator ','
set datafile missing 'nan'
set multiplot layout 1,2 title 'Γ_c(ρ, ν), soft backend'
set xlabel 'filling fraction ρ'
set ylabel 'plate frequency ν [Hz]'
set cblabel 'Γ_c'
set palette rgbformulae 33,13,10
set key off
set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1
plot 'OUT/pd/phase_diagram.csv' skip 1 using 1:2:3 with points pt 5 ps 7 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.3f\n±%.3f', $3, $4)) with labels font 'sans,8'
unset offsets
set xlabel 'filling fraction ρ'
set ylabel 'Γ_c'
set key outside right top
set offsets graph 0.05, graph 0.05, 0, 0
plot for [y in '50 70'] 'OUT/pd/phase_diagram.csv' skip 1 using ($2 == y ? $1 : 1/0):3:4 with yerrorlines title sprintf('ν = %s Hz', y)
unset multiplot
