// vinterp_accurate.f: the modules of vinterp_accurate, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f vinterp_accurate.f, iverilog -c vinterp_accurate.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/vinterp_accurate.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/vinterp_accurate.v
//   yosys -p 'read_verilog PKG/vinterp_accurate.v; hierarchy -libdir PKG -top vinterp_accurate'
vinterp_accurate_cordic_csa.v
vinterp_accurate_cordic_compress4.v
vinterp_accurate_cordic_add4.v
vinterp_accurate_cordic_add2.v
vinterp_accurate_cordic_shr.v
vinterp_accurate_cordic_angle.v
vinterp_accurate_cordic_front.v
vinterp_accurate_cordic_rom.v
vinterp_accurate_cordic_rotate.v
vinterp_accurate_cordic_finish.v
vinterp_accurate_cordic.v
vinterp_accurate.v
