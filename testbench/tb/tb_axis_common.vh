    // The stream side the AXI4-Stream testbenches share (testbench/tb/tb_axis_common.vh,
    // spliced in where each testbench marks it): the random stalls of both streams, the
    // wrapper's state after reset, and the rule that an output beat waiting for its handshake
    // stays valid with the same payload; the start of a run and the inputs after each clock.
    reg stall;
    reg [31:0] lfsr;
    reg last_m_wait;
    reg s_ready_at_edge, m_valid_at_edge;

    // One step of the LFSR that draws both streams' stalls.
    task agr_axis_step;
        lfsr = {lfsr[30:0], lfsr[31] ^ lfsr[21] ^ lfsr[1] ^ lfsr[0]};
    endtask

    // Whether the testbench offers an input beat on this clock (always with +nostall).
    function agr_axis_offer(input unused);
        agr_axis_offer = stall ? (lfsr[2:0] != 3'd0) : 1'b1;
    endfunction

    // Whether the testbench takes an output beat on this clock (always with +nostall).
    function agr_axis_take(input unused);
        agr_axis_take = stall ? (lfsr[12:10] != 3'd0 && lfsr[20:19] != 2'd0) : 1'b1;
    endfunction

    // Out of reset the wrapper takes input and gives no output.
    task agr_axis_after_reset;
        if (s_ready !== 1'b1 || m_valid !== 1'b0) begin
            $display("FAIL after reset: s_axis_tready %b (expected 1), m_axis_tvalid %b (expected 0)", s_ready, m_valid);
            $fatal(1);
        end
    endtask

    // An output beat that waited for its handshake on the last clock is still offered: `held`
    // says the output is valid with the same payload (`what` names the payload's signals).
    task agr_axis_check_held(input held, input integer beat, input [8*40-1:0] what);
        if (last_m_wait && !held) begin
            errors = errors + 1;
            if (errors <= 10)
                $display("MISMATCH m_axis_tvalid fell or %0s changed before the handshake (output %0d)", what, beat);
        end
    endtask

    // The start of a run: in reset with no beat offered or taken, no results, errors or
    // cycles yet, the stalls' LFSR seeded, the vectors read, stalls on unless +nostall, the
    // trace started if asked for.
    task agr_axis_begin;
        begin
            aresetn = 1'b0;
            s_valid = 1'b0;
            m_ready = 1'b0;
            got = 0;
            errors = 0;
            cycles = 0;
            last_m_wait = 1'b0;
            lfsr = 32'h1;
            agr_read_vectors;
            stall = !$test$plusargs("nostall");
            agr_trace;
        end
    endtask

    // The inputs for the next clock: a beat that was not taken stays (valid and data); while
    // vectors remain from `next` on, a new one (the testbench's `present(next)`) is offered at
    // random; the output is taken at random.
    task agr_axis_drive(input integer next_in);
        begin
            agr_axis_step;
            if (next_in < count) begin
                if (!s_valid || s_ready_at_edge) begin
                    present(next_in);
                    s_valid = agr_axis_offer(1'b0);
                end
            end else begin
                s_valid = 1'b0;
            end
            m_ready = agr_axis_take(1'b0);
        end
    endtask
