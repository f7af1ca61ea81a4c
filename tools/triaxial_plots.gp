# gnuplot -e "dir='OUT'" tools/triaxial_plots.gp   (after cemented_triaxial --out OUT)
set datafile separator ","
set terminal pngcairo size 1100,460 font "sans,11"
set output dir."/triaxial_curves.png"
set multiplot layout 1,2 title "Drained triaxial compression of the demo's samples (cf. the paper's Fig. 10)"
set grid
set key top right
set xlabel "axial strain (%)"
set ylabel "deviator stress q (kPa)"
files = "0 10 30"
labels = "uncemented 1% 3%"
plot for [i=1:3] dir."/triaxial_".word(files,i).".csv" every ::1 u ($1*100):2 w l lw 2 title word(labels,i)
set ylabel "volumetric strain (%), compression positive"
set key bottom left
plot for [i=1:3] dir."/triaxial_".word(files,i).".csv" every ::1 u ($1*100):($3*100) w l lw 2 title word(labels,i)
unset multiplot

set terminal pngcairo size 1100,460 font "sans,11"
set output dir."/breakage_statistics.png"
set multiplot layout 1,2 title "Bond breakage, 1% and 3% bond content (cf. the paper's Figs. 23 and 25)"
set xlabel "f_n at breakage"
set ylabel "share of broken bonds"
set key top right
set xrange [0:1]
set yrange [0:*]
bin(x) = 0.05 * floor(x / 0.05) + 0.025
stats dir."/breakage_10.csv" every ::1 u 3 nooutput
n10 = STATS_records
stats dir."/breakage_30.csv" every ::1 u 3 nooutput
n30 = STATS_records
set style fill transparent solid 0.5
set boxwidth 0.045
plot dir."/breakage_10.csv" every ::1 u (bin($3)):(1.0/n10) smooth frequency w boxes title "1%", \
     dir."/breakage_30.csv" every ::1 u (bin($3)):(1.0/n30) smooth frequency w boxes title "3%"
unset xrange
unset yrange
set size ratio 0.866
unset grid
unset xtics
unset ytics
unset border
unset xlabel
unset ylabel
set xrange [-0.05:1.05]
set yrange [-0.08:0.95]
set label 1 "f_s^2" at -0.04,-0.05
set label 2 "f_r^2" at 0.98,-0.05
set label 3 "f_t^2" at 0.47,0.91
set arrow 1 from 0,0 to 1,0 nohead
set arrow 2 from 1,0 to 0.5,0.866 nohead
set arrow 3 from 0.5,0.866 to 0,0 nohead
s(a,b,c) = a + b + c
plot dir."/breakage_10.csv" every ::1 u (strcol(1) eq "coupled" ? 0.5*(2*$5+$6)/s($4,$5,$6) : NaN):(0.866*$6/s($4,$5,$6)) \
       w p pt 7 ps 0.4 title "coupled, 1%", \
     dir."/breakage_30.csv" every ::1 u (strcol(1) eq "coupled" ? 0.5*(2*$5+$6)/s($4,$5,$6) : NaN):(0.866*$6/s($4,$5,$6)) \
       w p pt 7 ps 0.4 title "coupled, 3%"
unset multiplot

# The energy budget of the shear stage (cemented_triaxial's CSV columns 5-13),
# stacked: where the walls' work went.
set terminal pngcairo size 1400,460 font "sans,11"
set output dir."/energy_budget.png"
set multiplot layout 1,3 title "Energy budget of the shear stage: the walls' work (line) and where it went (stacked)"
unset label
unset arrow
set border
set xtics
set ytics
set grid
set size noratio
set autoscale
set xlabel "axial strain (%)"
set ylabel "energy (uJ)"
set key top left
set style fill solid 0.7 noborder
do for [i=1:3] {
  f = dir."/triaxial_".word(files,i).".csv"
  set title word(labels,i)
  plot f every ::1 u ($1*100):(($6+$7+$8+$9+$10+$11+$12)*1e6) w filledcurves x1 lc rgb "#9467bd" title "released by breakage", \
       f every ::1 u ($1*100):(($6+$7+$8+$9+$10+$11)*1e6) w filledcurves x1 lc rgb "#7f7f7f" title "kinetic", \
       f every ::1 u ($1*100):(($6+$7+$8+$9+$10)*1e6) w filledcurves x1 lc rgb "#2ca02c" title "local damping", \
       f every ::1 u ($1*100):(($6+$7+$8+$9)*1e6) w filledcurves x1 lc rgb "#d62728" title "twisting", \
       f every ::1 u ($1*100):(($6+$7+$8)*1e6) w filledcurves x1 lc rgb "#ff7f0e" title "rolling", \
       f every ::1 u ($1*100):(($6+$7)*1e6) w filledcurves x1 lc rgb "#1f77b4" title "sliding", \
       f every ::1 u ($1*100):($6*1e6) w filledcurves x1 lc rgb "#17becf" title "elastic (change)", \
       f every ::1 u ($1*100):($5*1e6) w l lw 2 lc rgb "black" title "boundary work"
}
unset multiplot
