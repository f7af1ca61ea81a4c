# gnuplot -e "dir='OUT'" tools/triaxial_plots.gp   (after cemented_triaxial --out OUT)
set datafile separator ","
set terminal pngcairo size 1100,460 font "sans,11"
set output dir."/triaxial_curves.png"
# What was run, from DIR/summary.csv (test, content, confining, void ratio, spheres, ..., file tag): the
# files and labels. Several confining stresses: each label names its pressure, and envelopes.png is drawn.
summary = dir."/summary.csv"
test = system("awk -F, 'NR == 2 { printf \"%s\", $1 }' ".summary)
pressures = system("awk -F, 'NR > 1 && !seen[$3]++ { n++ } END { printf \"%d\", n }' ".summary) + 0
# The file tags and labels of the rows `filter` selects (awk: "1" all, "$2 > 0" the cemented ones).
files_of(filter) = system("awk -F, 'NR > 1 && ".filter." { printf \"%s \", $10 }' ".summary)
labels_of(filter) = system("awk -F, -v several=".pressures." 'NR > 1 && ".filter." ".\
  "{ c = ($2 == 0) ? \"uncemented\" : sprintf(\"%g%%\", $2); if (several > 1) c = c \", \" $3 \" kPa\"; ".\
  "printf \"\\\"%s\\\" \", c }' ".summary)
files = files_of("1")
labels = labels_of("1")
cemented_files = files_of("$2 > 0")  # the breakage files
cemented_labels = labels_of("$2 > 0")
sample = system("awk -F, -v several=".pressures." 'NR == 2 { printf \"%d spheres, e0 = %.3f\", $5, $4; ".\
  "if ($1 == \"triaxial\" && several == 1) printf \", %g kPa\", $3 }' ".summary)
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
m = words(cemented_files)
set multiplot layout 1,2 title "Bond breakage (".sample."; cf. the paper's Figs. 23 and 25)"
set xlabel "f_n at breakage"
set ylabel "share of broken bonds"
set key top right
set xrange [0:1]
set yrange [0:*]
bin(x) = 0.05 * floor(x / 0.05) + 0.025
array broken[n]
do for [i=1:m] {
  stats dir."/breakage_".word(cemented_files,i).".csv" every ::1 u 3 nooutput
  broken[i] = STATS_records
}
set style fill transparent solid 0.5
set boxwidth 0.045
plot for [i=1:m] dir."/breakage_".word(cemented_files,i).".csv" every ::1 u (bin($3)):(1.0/broken[i]) smooth frequency \
     w boxes title word(cemented_labels,i)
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
plot for [i=1:m] dir."/breakage_".word(cemented_files,i).".csv" every ::1 \
       u (strcol(1) eq "coupled" ? 0.5*(2*$5+$6)/s($4,$5,$6) : NaN):(0.866*$6/s($4,$5,$6)) \
       w p pt 7 ps 0.4 title "coupled, ".word(cemented_labels,i)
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

# Several confining stresses (Fig. 18): the peak points in the p-q plane, a line per bond content.
if (pressures > 1) {
  set terminal pngcairo size 600,480 font "sans,11"
  set output dir."/envelopes.png"
  unset title
  set title "Peak states (".sample."; cf. the paper's Fig. 18)"
  contents = system("awk -F, 'NR > 1 && !seen[$2]++ { printf \"%s \", $2 }' ".summary)
  set xlabel "mean stress p at the peak (kPa)"
  set ylabel "peak deviator stress q (kPa)"
  set key top left
  set xrange [0:*]
  set yrange [0:*]
  plot for [c in contents] "< awk -F, 'NR > 1 && $2 == ".c."' ".summary u 9:6 w lp pt 7 lw 2 \
       title (c + 0 == 0 ? "uncemented" : c."%")
}
