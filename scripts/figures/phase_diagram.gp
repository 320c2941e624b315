## shaker phase-diagram: {{data}}, {{png}}, {{backend}}, the keys {{x_key}} and {{y_key}}, their titles
## {{x_title}} and {{y_title}}, {{y_values}} (the second key's values) and {{curve_title}} are filled in by C++;
## edit the rest freely. No system(): paths must never reach a shell.
set terminal pngcairo size 1300,560 font 'sans,11'
set output '{{png}}'
set datafile separator ','
set datafile missing 'nan'
set multiplot layout 1,2 title 'Γ_c({{x_key}}, {{y_key}}), {{backend}} backend'
set xlabel '{{x_title}}'
set ylabel '{{y_title}}'
set cblabel 'Γ_c'
set palette rgbformulae 33,13,10
set key off
set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1
plot '{{data}}' skip 1 using 1:2:3 with points pt 5 ps 7 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.3f\n±%.3f', $3, $4)) with labels font 'sans,8'
unset offsets
set xlabel '{{x_title}}'
set ylabel 'Γ_c'
set key outside right top
set offsets graph 0.05, graph 0.05, 0, 0
plot for [y in '{{y_values}}'] '{{data}}' skip 1 using ($2 == y ? $1 : 1/0):3:4 with yerrorlines title sprintf('{{curve_title}}', y)
unset multiplot
