// cordic2d_cascade_accurate.f: the modules of cordic2d_cascade_accurate, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic2d_cascade_accurate.f, iverilog -c cordic2d_cascade_accurate.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic2d_cascade_accurate.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic2d_cascade_accurate.v
//   yosys -p 'read_verilog PKG/cordic2d_cascade_accurate.v; hierarchy -libdir PKG -top cordic2d_cascade_accurate'
cordic2d_cascade_accurate_shr.v
cordic2d_cascade_accurate_add2.v
cordic2d_cascade_accurate_angle.v
cordic2d_cascade_accurate_iter.v
cordic2d_cascade_accurate_range.v
cordic2d_cascade_accurate_shr_z.v
cordic2d_cascade_accurate_add2_z.v
cordic2d_cascade_accurate_finish.v
cordic2d_cascade_accurate_finish_z.v
cordic2d_cascade_accurate.v
