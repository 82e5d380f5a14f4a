    // ---- The interpolator's vector word (testbench/tb/tb_vinterp_word.vh; agr splices it
    // into both interpolator testbenches, the core's and its AXI4-Stream wrapper's): the
    // widths of its fields, their offsets (low field first: z, y, x, k, iters, steps, dphi,
    // dtheta, phi0, theta0) and the vectors read.
    localparam A = `AGR_A;
    localparam IB = `AGR_IB;
    localparam W = `AGR_W;
    localparam S = `AGR_S;
    localparam DTB = `AGR_DTB;
    localparam DPB = `AGR_DPB;
    localparam LAT = `AGR_LAT;
    localparam DEPTH = `AGR_DEPTH;
    localparam K0 = 3 * W;
    localparam IT0 = K0 + S;
    localparam ST0 = IT0 + IB;
    localparam DP0 = ST0 + S;
    localparam DT0 = DP0 + DPB;
    localparam PH0 = DT0 + DTB;
    localparam TH0 = PH0 + A;
    localparam VW = TH0 + A;
    reg [VW-1:0] mem [0:DEPTH];
    // ---- end of the interpolator's vector word
