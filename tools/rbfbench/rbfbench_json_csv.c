/* rbfbench's machine-readable results: the JSON document (every figure of the
 * text table, each frame's time, the counts) and the CSV table (one row per
 * variant). docs/rbfbench.md describes the keys. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>

#include "rbfbench.h"

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        const unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.9g", x);
    else
        fprintf(f, "null");
}

static void json_metrics(FILE *f, const char *name, const metrics *m)
{
    fprintf(f, ", \"%s\": ", name);
    if (!m->valid) {
        fprintf(f, "null");
        return;
    }
    fprintf(f, "{\"rmse\": ");
    json_num(f, m->rmse);
    fprintf(f, ", \"max_abs\": ");
    json_num(f, m->max_abs);
    fprintf(f, ", \"psnr_db\": ");
    json_num(f, m->psnr);
    fprintf(f, "}");
}

/* The run: command, machine, preset, scene, camera and parameters. */
static void json_setup(FILE *f, const run_info *ri)
{
    const options *o = ri->o;
    const bench_scene *s = ri->s;
    const rbf_render_params *p = &s->params;
    const rbf_camera *c = &s->camera;
    fprintf(f, "{\n  \"tool\": \"rbfbench\",\n  \"command\": ");
    json_string(f, ri->command);
    fprintf(f, ",\n  \"cpu\": {\"model\": ");
    json_string(f, ri->cpu);
    fprintf(f, ", \"logical_cpus\": %d, \"load_average_start\": ", ri->cpus);
    json_num(f, ri->load_start);
    fprintf(f, ", \"load_average_end\": ");
    json_num(f, ri->load_end);
    fprintf(f, "},\n  \"threads\": %d,\n", ri->threads);
    fprintf(f, "  \"preset\": ");
    if (o->preset == PRESET_NONE)
        fprintf(f, "null");
    else
        json_string(f, o->preset == PRESET_PEER ? "peer" : "clustered1m");
    fprintf(f, ",\n  \"scene\": {\"name\": ");
    json_string(f, s->name);
    fprintf(f, ", \"n\": %zu, \"seed\": %llu, \"num_fields\": %u, \"mean_radius\": ",
            ri->info.num_particles, (unsigned long long)s->seed, ri->info.num_fields);
    json_num(f, s->mean_radius);
    fprintf(f, ", \"max_radius\": ");
    json_num(f, ri->info.max_radius);
    fprintf(f, ", \"bvh_build_ms\": ");
    json_num(f, ri->info.build_ms);
    fprintf(f, ", \"bvh_nodes\": %zu, \"bvh_leaves\": %zu, \"bvh_depth\": %zu, \"leaf_size\": %d, "
               "\"bytes\": %zu, \"bytes_per_particle\": ",
            ri->info.bvh_nodes, ri->info.bvh_leaves, ri->info.bvh_depth, s->leaf_size,
            ri->info.bytes);
    json_num(f, (double)ri->info.bytes / (double)ri->info.num_particles);
    fprintf(f, ", \"staged_bytes\": %zu", ri->info.staged_bytes);
    if (s->full_n)
        fprintf(f, ", \"subset_of\": %zu", s->full_n);
    fprintf(f, "},\n  \"camera\": {\"projection\": \"%s\", \"eye\": [%g, %g, %g], \"look_at\": "
               "[%g, %g, %g], \"up\": [%g, %g, %g], \"fovy_degrees\": %g},\n",
            c->projection == RBF_PERSPECTIVE ? "perspective" : "orthographic", c->eye[0],
            c->eye[1], c->eye[2], c->look_at[0], c->look_at[1], c->look_at[2], c->up[0], c->up[1],
            c->up[2], c->fovy_degrees);
    fprintf(f, "  \"params\": {\"width\": %d, \"height\": %d, \"dt\": %.9g, \"dt_source\": ",
            p->width, p->height, p->dt);
    json_string(f, s->dt_note);
    fprintf(f, ", \"sigma\": %g, \"kappa\": %g, \"alpha_ext\": %g, \"buffer_len\": %d, "
               "\"tile\": %d, \"threads_requested\": %d, \"exp\": \"%s\", \"frames\": %d, "
               "\"kernel_seconds\": %g, \"kernel_reps\": %d, \"kernel\": \"%s\"},\n",
            p->sigma, p->kappa, p->alpha_ext, p->buffer_len, p->tile_size, p->threads,
            exp_name(p->exp_mode), o->frames, o->kernel_seconds,
            KERNEL_REPS, rbf_kernel_name(p->kernel));
}

/* The sweep, the target error's plan and the error check's setting. */
static void json_sweep_target_error(FILE *f, const run_info *ri)
{
    const options *o = ri->o;
    const bench_scene *s = ri->s;
    fprintf(f, "  \"sweep\": ");
    if (o->sweep == SWEEP_NONE)
        fprintf(f, "null");
    else
        json_string(f, sweep_names[o->sweep]);
    fprintf(f, ",\n  \"target\": ");
    if (s->target_error > 0.0) {
        fprintf(f, "{\"target_error\": %g, \"predicted\": ", s->target_error);
        json_num(f, s->plan.predicted);
        fprintf(f, ", \"truncation\": ");
        json_num(f, s->plan.truncation);
        fprintf(f, ", \"step\": ");
        json_num(f, s->plan.step);
        fprintf(f, ", \"termination\": ");
        json_num(f, s->plan.termination);
        fprintf(f, ", \"pilot_renders\": %d, \"plan_ms\": ", s->plan.pilot_renders);
        json_num(f, s->plan_ms);
        fprintf(f, ", \"plan_cpu_ms\": ");
        json_num(f, s->plan_cpu_ms);
        fprintf(f, ", \"pilot_evaluations\": %llu, \"pilot_kernel_slots\": %llu",
                (unsigned long long)s->plan.pilot_evaluations,
                (unsigned long long)s->plan.pilot_kernel_slots);
        fprintf(f, "}");
    } else {
        fprintf(f, "null");
    }
    fprintf(f, ",\n  \"error\": ");
    if (o->no_error) {
        fprintf(f, "null");
    } else {
        fprintf(f, "{\"width\": %d, \"height\": %d, \"references\": %d, \"reference_ms\": ",
                o->err_w, o->err_h, ri->ref_count);
        json_num(f, ri->ref_ms);
        fprintf(f, ", \"converged\": {\"dt\": %.9g, \"sigma\": %g, \"alpha_ext\": %g, "
                   "\"kernel\": \"%s\"}}",
                ri->conv.dt, ri->conv.sigma, ri->conv.alpha_ext, rbf_kernel_name(ri->conv.kernel));
    }
}

/* One timed variant (the i-th of v). */
static void json_result(FILE *f, const run_info *ri, const variant *v, int nv, int i)
{
    const options *o = ri->o;
    const variant *x = &v[i];
    int k;
    fprintf(f, "    {\"backend\": \"%s\", \"lanes\": %d, \"packet\": [%d, %d], ",
            rbf_isa_name(x->params.isa), x->lanes, x->pw, x->ph);
    if (o->sweep != SWEEP_NONE) {
        fprintf(f, "\"value\": ");
        if (o->sweep == SWEEP_EXP)
            json_string(f, exp_name((rbf_exp_mode)(int)x->value));
        else if (o->sweep == SWEEP_KERNEL)
            json_string(f, rbf_kernel_name((rbf_kernel)(int)x->value));
        else
            json_num(f, x->value);
        fprintf(f, ", ");
    }
    fprintf(f, "\"median_ms\": ");
    json_num(f, x->median);
    fprintf(f, ", \"min_ms\": ");
    json_num(f, x->min);
    fprintf(f, ", \"warmup_ms\": ");
    json_num(f, x->warmup_ms);
    fprintf(f, ", \"frames_ms\": [");
    for (k = 0; k < o->frames; ++k) {
        if (k)
            fprintf(f, ", ");
        json_num(f, x->ms[k]);
    }
    fprintf(f, "], \"speedup_vs_scalar\": ");
    json_num(f, ratio_to(v, nv, i, RBF_ISA_SCALAR));
    fprintf(f, ", \"speedup_vs_sse\": ");
    json_num(f, ratio_to(v, nv, i, RBF_ISA_SSE));
    fprintf(f, ", \"samples\": %llu, \"evaluations\": %llu, \"kernel_slots\": %llu, "
               "\"kernel_rows_reached\": %llu, \"particles_visited\": %llu, "
               "\"nodes_visited\": %llu, \"passes\": %llu, \"samples_per_s\": ",
            (unsigned long long)x->stats.samples, (unsigned long long)x->stats.evaluations,
            (unsigned long long)x->stats.kernel_slots,
            (unsigned long long)x->stats.kernel_rows_reached,
            (unsigned long long)x->stats.particles_visited,
            (unsigned long long)x->stats.nodes_visited, (unsigned long long)x->stats.passes);
    json_num(f, samples_per_s(x));
    fprintf(f, ", \"evaluations_per_s\": ");
    json_num(f, evals_per_s(x));
    fprintf(f, ", \"kernel_rate\": ");
    json_num(f, x->kernel_rate);
    fprintf(f, ", \"efficiency\": ");
    json_num(f, evals_per_s(x) / x->kernel_rate);
    fprintf(f, ", \"mask_efficiency_bound\": ");
    json_num(f, mask_bound(x));
    fprintf(f, ", \"bvh_build_ms\": ");
    json_num(f, x->build_ms);
    fprintf(f, ", \"bytes\": %zu", x->bytes);
    json_metrics(f, "error", &x->err_same);
    fprintf(f, ", \"kernel\": \"%s\", \"dt\": %.9g, \"sigma\": %g",
            rbf_kernel_name(x->params.kernel), x->params.dt, x->params.sigma);
    if (o->sweep != SWEEP_NONE || o->set_conv)
        json_metrics(f, "error_converged", &x->err_conv);
}

void write_json(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    int i;
    json_setup(f, ri);
    json_sweep_target_error(f, ri);
    fprintf(f, ",\n  \"results\": [\n");
    for (i = 0; i < nv; ++i) {
        json_result(f, ri, v, nv, i);
        fprintf(f, "}%s\n", i + 1 < nv ? "," : "");
    }
    fprintf(f, "  ],\n  \"grid_baseline\": [");
    for (i = 0; i < ri->num_grid; ++i) {
        const grid_result *r = &ri->grid[i];
        fprintf(f, "%s\n    {\"spacing\": ", i ? "," : "");
        json_num(f, r->spacing);
        fprintf(f, ", \"dims\": [%d, %d, %d], \"bytes\": %zu, \"resample_ms\": ", r->info.dims[0],
                r->info.dims[1], r->info.dims[2], r->info.bytes);
        json_num(f, r->info.resample_ms);
        fprintf(f, ", \"median_ms\": ");
        json_num(f, r->median);
        fprintf(f, ", \"min_ms\": ");
        json_num(f, r->min);
        fprintf(f, ", \"samples\": %llu", (unsigned long long)r->samples);
        json_metrics(f, "error", &r->err_same);
        if (has_conv(o))
            json_metrics(f, "error_converged", &r->err_conv);
        fprintf(f, "}");
    }
    fprintf(f, "%s],\n  \"peak_rss_kb\": %ld\n}\n", ri->num_grid ? "\n  " : "", ri->rss_kb);
}

static void csv_num(FILE *f, double x)
{
    fputc(',', f);
    if (isfinite(x))
        fprintf(f, "%.9g", x);
}

void write_csv(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    int i;
    fprintf(f, "scene,n,width,height,dt,sigma,alpha_ext,buffer_len,exp,threads,sweep,value,"
               "backend,lanes,packet_w,packet_h,median_ms,min_ms,speedup_vs_scalar,"
               "speedup_vs_sse,samples_per_s,evaluations_per_s,kernel_rate,efficiency,"
               "bvh_build_ms,bytes,bytes_per_particle,rmse,max_abs,psnr_db,rmse_converged,"
               "max_abs_converged,psnr_db_converged\n");
    for (i = 0; i < nv; ++i) {
        const variant *x = &v[i];
        const rbf_render_params *p = &x->params;
        char val[32] = "";
        if (o->sweep != SWEEP_NONE)
            value_label(o, x->value, val, sizeof val);
        fprintf(f, "%s,%zu,%d,%d,%.9g,%g,%g,%d,%s,%d,%s,%s,%s,%d,%d,%d", ri->s->name,
                ri->info.num_particles, p->width, p->height, p->dt, p->sigma, p->alpha_ext,
                p->buffer_len, exp_name(p->exp_mode), ri->threads,
                o->sweep == SWEEP_NONE ? "" : sweep_names[o->sweep], val, rbf_isa_name(p->isa),
                x->lanes, x->pw, x->ph);
        csv_num(f, x->median);
        csv_num(f, x->min);
        csv_num(f, ratio_to(v, nv, i, RBF_ISA_SCALAR));
        csv_num(f, ratio_to(v, nv, i, RBF_ISA_SSE));
        csv_num(f, samples_per_s(x));
        csv_num(f, evals_per_s(x));
        csv_num(f, x->kernel_rate);
        csv_num(f, evals_per_s(x) / x->kernel_rate);
        csv_num(f, x->build_ms);
        csv_num(f, (double)x->bytes);
        csv_num(f, (double)x->bytes / (double)ri->info.num_particles);
        csv_num(f, x->err_same.valid ? x->err_same.rmse : NAN);
        csv_num(f, x->err_same.valid ? x->err_same.max_abs : NAN);
        csv_num(f, x->err_same.valid ? x->err_same.psnr : NAN);
        csv_num(f, x->err_conv.valid ? x->err_conv.rmse : NAN);
        csv_num(f, x->err_conv.valid ? x->err_conv.max_abs : NAN);
        csv_num(f, x->err_conv.valid ? x->err_conv.psnr : NAN);
        fputc('\n', f);
    }
}
