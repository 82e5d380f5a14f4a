// Self-checking testbench of agr's AXI4-Stream wrapper of the vector interpolator
// (`agr generate vinterp --interface axis`).
//
// Vectors: as tb_vinterp.v ($readmemh of +VECTORS=<path>; word 0 the count, then one word per
// interpolated vector: {theta0, phi0, dtheta, dphi, steps, iters, k, x, y, z}, the spans one
// after the other). One input beat per span: s_axis_tdata holds theta0, phi0, dtheta, dphi
// (sign-extended) and steps (zero-extended), each in whole bytes at the offsets the defines
// give, s_axis_tuser iters. Every output beat must be the next vector's {x, y, z} (each
// sign-extended to WB bits), with m_axis_tlast high exactly on a span's last step (k =
// steps - 1), in order, and exactly count of them.
// Unless +nostall, s_axis_tvalid and m_axis_tready are pseudo-random (and independent); the
// protocol is checked: the wrapper's TVALID stays high and its TDATA and TLAST still until the
// handshake (the testbench's own input beats obey the same rule).
// Prints `PASS <count> vectors` and finishes, or prints MISMATCH lines and `FAIL ...` and
// exits with $fatal.
`timescale 1ns / 1ps
`default_nettype none
module tb;
    localparam A = `AGR_A;
    localparam IB = `AGR_IB;
    localparam W = `AGR_W;
    localparam WB = `AGR_WB;
    localparam S = `AGR_S;
    localparam DTB = `AGR_DTB;
    localparam DPB = `AGR_DPB;
    localparam SB = `AGR_SB;
    localparam PH_L = `AGR_PH_L;
    localparam DT_L = `AGR_DT_L;
    localparam DP_L = `AGR_DP_L;
    localparam ST_L = `AGR_ST_L;
    localparam DEPTH = `AGR_DEPTH;
    localparam LAT = `AGR_LAT;
    // The vector word, low field first: z, y, x, k, iters, steps, dphi, dtheta, phi0, theta0.
    localparam K0 = 3 * W;
    localparam IT0 = K0 + S;
    localparam ST0 = IT0 + IB;
    localparam DP0 = ST0 + S;
    localparam DT0 = DP0 + DPB;
    localparam PH0 = DT0 + DTB;
    localparam TH0 = PH0 + A;
    localparam VW = TH0 + A;

    reg [VW-1:0] mem [0:DEPTH];
    reg clk;
    reg aresetn;
    reg s_valid;
    wire s_ready;
    reg [SB-1:0] s_data;
    reg [IB-1:0] s_user;
    wire m_valid;
    reg m_ready;
    wire [3*WB-1:0] m_data;
    wire m_last;

    `AGR_DUT dut (.aclk(clk), .aresetn(aresetn), .s_axis_tvalid(s_valid), .s_axis_tready(s_ready), .s_axis_tdata(s_data),
                  .s_axis_tuser(s_user), .m_axis_tvalid(m_valid), .m_axis_tready(m_ready), .m_axis_tdata(m_data),
                  .m_axis_tlast(m_last));

    reg [2047:0] path;
    reg [2047:0] trace_file;
    integer count, next_span, got, errors, cycles, limit;
    reg [VW-1:0] e;
    reg [3*WB-1:0] want;
    reg want_last;
    reg [3*WB:0] last_m;
    reg m_last_at_edge;
    reg [3*WB-1:0] m_data_at_edge;

    // @agr-common (testbench/tb/tb_common.vh)

    // @agr-axis-common (testbench/tb/tb_axis_common.vh)

    function [WB-1:0] sx_w(input [W-1:0] v);
        sx_w = {{(WB - W){v[W-1]}}, v};
    endfunction

    // The input beat of the span whose first vector is word k + 1.
    task present(input integer k);
        begin
            e = mem[k + 1];
            s_data = {SB{1'b0}};
            s_data[PH_L-1:0] = {{(PH_L - A){e[TH0+A-1]}}, e[TH0+A-1:TH0]};
            s_data[DT_L-1:PH_L] = {{(DT_L - PH_L - A){e[PH0+A-1]}}, e[PH0+A-1:PH0]};
            s_data[DP_L-1:DT_L] = {{(DP_L - DT_L - DTB){e[DT0+DTB-1]}}, e[DT0+DTB-1:DT0]};
            s_data[ST_L-1:DP_L] = {{(ST_L - DP_L - DPB){e[DP0+DPB-1]}}, e[DP0+DPB-1:DP0]};
            s_data[ST_L+S-1:ST_L] = e[ST0+S-1:ST0];
            s_user = e[IT0+IB-1:IT0];
        end
    endtask

    initial begin
        clk = 1'b0;
        s_data = {SB{1'b0}};
        s_user = {IB{1'b0}};
        next_span = 0;
        agr_axis_begin;
        limit = 16 * (count + LAT) * (LAT + 2) + 100;
        repeat (3) @(posedge clk);
        #1 aresetn = 1'b1;
        #1;
        agr_axis_after_reset;
    end

    always #5 clk = ~clk;

    // Everything happens at the falling edge: look at what the last rising edge did (the
    // handshakes as sampled there), then set the inputs for the next one.
    always @(negedge clk) begin
        if (aresetn) begin
            cycles = cycles + 1;
            if (next_span < count && s_valid && s_ready_at_edge) begin
                e = mem[next_span + 1];
                next_span = next_span + e[ST0+S-1:ST0];
            end
            if (m_valid_at_edge && m_ready) begin
                e = mem[got + 1];
                want = {sx_w(e[W-1:0]), sx_w(e[2*W-1:W]), sx_w(e[3*W-1:2*W])};
                want_last = e[K0+S-1:K0] + 1 == e[ST0+S-1:ST0];
                if (m_data_at_edge !== want || m_last_at_edge !== want_last) begin
                    errors = errors + 1;
                    if (errors <= 10)
                        $display("MISMATCH vector %0d: span theta0=%0d phi0=%0d steps=%0d iters=%0d, step %0d: expected tdata %h tlast %b, got %h tlast %b",
                            got, $signed(e[TH0+A-1:TH0]), $signed(e[PH0+A-1:PH0]), e[ST0+S-1:ST0], e[IT0+IB-1:IT0], e[K0+S-1:K0],
                            want, want_last, m_data_at_edge, m_last_at_edge);
                end
                got = got + 1;
            end
            agr_axis_check_held(m_valid === 1'b1 && {m_last, m_data} === last_m, got, "m_axis_tdata / m_axis_tlast");
            agr_end(got, count, errors, cycles, limit);
            agr_axis_drive(next_span);
        end
    end

    always @(posedge clk) begin
        s_ready_at_edge <= s_ready;
        m_valid_at_edge <= m_valid;
        m_data_at_edge <= m_data;
        m_last_at_edge <= m_last;
        last_m_wait <= m_valid && !m_ready && aresetn;
        last_m <= {m_last, m_data};
    end
endmodule
`default_nettype wire
