// vinterp_paper.f: the modules of vinterp_paper, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f vinterp_paper.f, iverilog -c vinterp_paper.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/vinterp_paper.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/vinterp_paper.v
//   yosys -p 'read_verilog PKG/vinterp_paper.v; hierarchy -libdir PKG -top vinterp_paper'
vinterp_paper_cordic_csa.v
vinterp_paper_cordic_compress4.v
vinterp_paper_cordic_csnorm.v
vinterp_paper_cordic_add4.v
vinterp_paper_cordic_add2.v
vinterp_paper_cordic_shr.v
vinterp_paper_cordic_angle.v
vinterp_paper_cordic_front.v
vinterp_paper_cordic_rom.v
vinterp_paper_cordic_rotate.v
vinterp_paper_cordic_finish.v
vinterp_paper_cordic.v
vinterp_paper.v
