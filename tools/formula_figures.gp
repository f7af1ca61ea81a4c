# gnuplot -e "data='DIR'; out='docs/figures'" tools/formula_figures.gp
set terminal pngcairo size 1100,460 font "sans,11"
set output out."/stiffness_vs_slenderness.png"
set multiplot layout 1,2 title "Bond stiffness against slenderness m = H_b/D_b (Eqs. 3 and 7), E_b = D_b = 1"
set logscale xy
set grid
set xlabel "m = H_b / D_b"
set key top right
set format y "10^{%L}"
set format x "10^{%L}"
set ylabel "K_{n,b} / ({/Symbol p} E_b D_b)"
plot for [i=2:6] data."/stiffness_vs_slenderness.dat" u 1:i w l lw 2 \
     title sprintf("n = %s", word("1 2 3.45 10 100", i-1)), \
     1/(4*x) w l dt 2 lc rgb "black" title "flat cylinder 1/(4m)"
set ylabel "K_{r,b} / ({/Symbol p} E_b D_b^3)"
plot for [i=7:11] data."/stiffness_vs_slenderness.dat" u 1:i w l lw 2 \
     title sprintf("n = %s", word("1 2 3.45 10 100", i-6)), \
     1/(64*x) w l dt 2 lc rgb "black" title "flat cylinder 1/(64m)"
unset multiplot

set terminal pngcairo size 700,480 font "sans,11"
set output out."/failure_envelopes.png"
unset logscale
set format x "%g"
set format y "%g"
set title "Failure envelopes of the bond material (Eq. 12, paper's fit; cf. Fig. 6)"
set xlabel "f_n = (F_{n,b} + R_{nt}) / (R_{nc} + R_{nt})"
set ylabel "S_i"
set key top right
plot data."/failure_envelopes.dat" u 1:2 w l lw 2 title "S_s (shear)", \
     "" u 1:3 w l lw 2 title "S_r (rolling)", \
     "" u 1:4 w l lw 2 title "S_t (twisting)"
