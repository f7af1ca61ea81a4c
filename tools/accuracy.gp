# gnuplot -e "dir='DIR'; out='docs/figures'" tools/accuracy.gp   (after accuracy_study DIR)
set datafile separator ","
set terminal pngcairo size 1100,460 font "sans,11" noenhanced
set output out."/accuracy.png"
set multiplot layout 1,2 title "Error against time step and run time (verification problems, docs/accuracy.md)"
set logscale xy
set grid
set format y "%.0e"
set key bottom right font ",9"
set xlabel "dt / critical_time_step"
set ylabel "relative error"
problems = "a_normal_vibration b_rotational_vibration c_shear_to_breakage d_chain_to_breakage"
sel(p, s, f) = (strcol(1) eq p && strcol(2) eq s && strcol(3) eq f)
plot for [i=1:4] dir."/accuracy.csv" every ::1 u (sel(word(problems,i),"double","full") ? $4 : NaN):5 w p pt 7 ps 1.2 title word(problems,i)." double", \
     for [i=1:4] dir."/accuracy.csv" every ::1 u (sel(word(problems,i),"float","full") ? $4 : NaN):5 w p pt 6 ps 1.2 title word(problems,i)." float"
set xlabel "total run time (s)"
set format x "%.0e"
plot for [i=1:4] dir."/accuracy.csv" every ::1 u (sel(word(problems,i),"double","full") ? $7 : NaN):5 w p pt 7 ps 1.2 title word(problems,i)." double", \
     for [i=1:4] dir."/accuracy.csv" every ::1 u (sel(word(problems,i),"float","full") ? $7 : NaN):5 w p pt 6 ps 1.2 title word(problems,i)." float"
unset multiplot
