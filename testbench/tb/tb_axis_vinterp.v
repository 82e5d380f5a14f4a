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
    localparam WB = `AGR_WB;
    localparam SB = `AGR_SB;
    localparam PH_L = `AGR_PH_L;
    localparam DT_L = `AGR_DT_L;
    localparam DP_L = `AGR_DP_L;
    localparam ST_L = `AGR_ST_L;
    localparam ACLK_PS = 10000;
    localparam MB = 3 * WB;
    localparam MPW = MB + 1;
    // @agr-vinterp-word (testbench/tb/tb_vinterp_word.vh)

    reg [IB-1:0] s_user;
    wire m_last;

    reg [2047:0] path;
    reg [2047:0] trace_file;
    integer count, next_span, got, errors, cycles, limit;
    reg [VW-1:0] e;
    reg [3*WB-1:0] want;
    reg want_last;

    // @agr-common (testbench/tb/tb_common.vh)

    // @agr-axis-common (testbench/tb/tb_axis_common.vh)

    `AGR_DUT dut (.aclk(aclk), .aresetn(aresetn), .s_axis_tvalid(s_valid), .s_axis_tready(s_ready), .s_axis_tdata(s_data),
                  .s_axis_tuser(s_user), .m_axis_tvalid(m_valid), .m_axis_tready(m_ready), .m_axis_tdata(m_data),
                  .m_axis_tlast(m_last));
    assign m_payload = {m_last, m_data};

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
        s_data = {SB{1'b0}};
        s_user = {IB{1'b0}};
        next_span = 0;
        agr_axis_begin;
        limit = 16 * (count + LAT) * (LAT + 2) + 100;
        agr_axis_release;
    end

    // Everything happens at the falling edge: look at what the last rising edge did (the
    // handshakes as sampled there), then set the inputs for the next one.
    always @(negedge aclk) begin
        if (aresetn) begin
            cycles = cycles + 1;
            if (agr_axis_took(next_span)) begin
                e = mem[next_span + 1];
                next_span = next_span + e[ST0+S-1:ST0];
            end
            if (agr_axis_gave(1'b0)) begin
                e = mem[got + 1];
                want = {sx_w(e[W-1:0]), sx_w(e[2*W-1:W]), sx_w(e[3*W-1:2*W])};
                want_last = e[K0+S-1:K0] + 1 == e[ST0+S-1:ST0];
                if (m_payload_at_edge !== {want_last, want}) begin
                    errors = errors + 1;
                    if (errors <= 10)
                        $display("MISMATCH vector %0d: span theta0=%0d phi0=%0d steps=%0d iters=%0d, step %0d: expected tdata %h tlast %b, got %h tlast %b",
                            got, $signed(e[TH0+A-1:TH0]), $signed(e[PH0+A-1:PH0]), e[ST0+S-1:ST0], e[IT0+IB-1:IT0], e[K0+S-1:K0],
                            want, want_last, m_payload_at_edge[3*WB-1:0], m_payload_at_edge[3*WB]);
                end
                got = got + 1;
            end
            agr_axis_check_held(got, "m_axis_tdata / m_axis_tlast");
            agr_end(got, count, errors, cycles, limit);
            agr_axis_drive(next_span);
        end
    end
endmodule
`default_nettype wire
