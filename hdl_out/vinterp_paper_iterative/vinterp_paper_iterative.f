// vinterp_paper_iterative.f: the modules of vinterp_paper_iterative, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f vinterp_paper_iterative.f, iverilog -c vinterp_paper_iterative.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/vinterp_paper_iterative.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/vinterp_paper_iterative.v
//   yosys -p 'read_verilog PKG/vinterp_paper_iterative.v; hierarchy -libdir PKG -top vinterp_paper_iterative'
vinterp_paper_iterative_cordic_csa.v
vinterp_paper_iterative_cordic_compress4.v
vinterp_paper_iterative_cordic_csnorm.v
vinterp_paper_iterative_cordic_add4.v
vinterp_paper_iterative_cordic_add2.v
vinterp_paper_iterative_cordic_shr1.v
vinterp_paper_iterative_cordic_shr2.v
vinterp_paper_iterative_cordic_angle.v
vinterp_paper_iterative_cordic_front.v
vinterp_paper_iterative_cordic_rom.v
vinterp_paper_iterative_cordic_rotate.v
vinterp_paper_iterative_cordic_atan.v
vinterp_paper_iterative_cordic_finish.v
vinterp_paper_iterative_cordic.v
vinterp_paper_iterative.v
