# gnuplot -e "dir='OUT'" tools/triaxial_plots.gp   (after cemented_triaxial --out OUT)
set datafile separator ","
set terminal pngcairo size 1100,460 font "sans,11"
set output dir."/triaxial_curves.png"
# What was run, from DIR/summary.csv (test, content, confining, void ratio, spheres, ...): the files and labels.
summary = dir."/summary.csv"
test = system("awk -F, 'NR == 2 { printf \"%s\", $1 }' ".summary)
files = system("awk -F, 'NR > 1 { printf \"%d \", $2 * 10 + 0.5 }' ".summary)
labels = system("awk -F, 'NR > 1 { if ($2 == 0) printf \"uncemented \"; else printf \"%g%% \", $2 }' ".summary)
sample = system("awk -F, 'NR == 2 { printf \"%d spheres, e0 = %.3f\", $5, $4; if ($1 == \"triaxial\") printf \", %g kPa\", $3 }' ".summary)
n = words(files)
set multiplot layout 1,2 title (test eq "unconfined" ? "Unconfined compression" : "Drained triaxial compression")." (".sample."; cf. the paper's Fig. ".(test eq "unconfined" ? "17" : "10").")"
set grid
set key top right
set xlabel "axial strain (%)"
set ylabel "deviator stress q (kPa)"
plot for [i=1:n] dir."/".test."_".word(files,i).".csv" every ::1 u ($1*100):2 w l lw 2 title word(labels,i)
if (test eq "unconfined") {  # no volume without lateral walls: the broken bonds instead (Fig. 10b)
  set ylabel "broken bonds (%)"
  set key top left
  plot for [i=1:n] dir."/".test."_".word(files,i).".csv" every ::1 u ($1*100):($4*100) w l lw 2 title word(labels,i)
} else {
  set ylabel "volumetric strain (%), compression positive"
  set key bottom left
  plot for [i=1:n] dir."/".test."_".word(files,i).".csv" every ::1 u ($1*100):($3*100) w l lw 2 title word(labels,i)
}
unset multiplot

set terminal pngcairo size 1100,460 font "sans,11"
set output dir."/breakage_statistics.png"
# The cemented contents only (their breakage files).
first = (word(files, 1) eq "0") ? 2 : 1
set multiplot layout 1,2 title "Bond breakage (".sample."; cf. the paper's Figs. 23 and 25)"
set xlabel "f_n at breakage"
set ylabel "share of broken bonds"
set key top right
set xrange [0:1]
set yrange [0:*]
bin(x) = 0.05 * floor(x / 0.05) + 0.025
array broken[n]
do for [i=first:n] {
  stats dir."/breakage_".word(files,i).".csv" every ::1 u 3 nooutput
  broken[i] = STATS_records
}
set style fill transparent solid 0.5
set boxwidth 0.045
plot for [i=first:n] dir."/breakage_".word(files,i).".csv" every ::1 u (bin($3)):(1.0/broken[i]) smooth frequency \
     w boxes title word(labels,i)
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
plot for [i=first:n] dir."/breakage_".word(files,i).".csv" every ::1 \
       u (strcol(1) eq "coupled" ? 0.5*(2*$5+$6)/s($4,$5,$6) : NaN):(0.866*$6/s($4,$5,$6)) \
       w p pt 7 ps 0.4 title "coupled, ".word(labels,i)
unset multiplot

# The energy budget of the shear stage (cemented_triaxial's CSV columns 5-13),
# stacked: where the walls' work went.
set terminal pngcairo size 1400,460 font "sans,11"
set output dir."/energy_budget.png"
set multiplot layout 1,n title "Energy budget of the shear stage: the walls' work (line) and where it went (stacked)"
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
do for [i=1:n] {
  f = dir."/".test."_".word(files,i).".csv"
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
