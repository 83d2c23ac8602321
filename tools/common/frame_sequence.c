/* Numbered frames, progress bar, MP4 through ffmpeg (frame_sequence.h). */
#define _POSIX_C_SOURCE 200809L
#include "frame_sequence.h"

#include "commit_file.h"
#include "mp4_check.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int rbft_frame_digits(size_t frames)
{
    int d = 1;
    size_t last = frames ? frames - 1 : 0;
    while (last >= 10) {
        last /= 10;
        ++d;
    }
    return d < 4 ? 4 : d;
}

int rbft_frame_path(const char *output, size_t frame, int digits, int pattern, char *out,
                    size_t cap)
{
    const char *slash = strrchr(output, '/'), *dot = strrchr(output, '.');
    size_t stem, len = 0, i;
    char num[48];
    if (!dot || (slash && dot < slash))
        dot = output + strlen(output);
    stem = (size_t)(dot - output);
    if (pattern)
        snprintf(num, sizeof num, "_%%0%dd", digits);
    else
        snprintf(num, sizeof num, "_%0*zu", digits, frame);
    for (i = 0; i < stem; ++i) { /* the stem, '%' doubled for a pattern */
        if (len + 3 > cap)
            return 0;
        out[len++] = output[i];
        if (pattern && output[i] == '%')
            out[len++] = '%';
    }
    if (len + strlen(num) + strlen(dot) + 1 > cap)
        return 0;
    strcpy(out + len, num);
    strcat(out, dot);
    return 1;
}

void rbft_progress(FILE *f, size_t done, size_t total)
{
    const int width = 30;
    int k, full = total ? (int)((double)width * (double)done / (double)total) : width;
    fputc('\r', f);
    fputc('[', f);
    for (k = 0; k < width; ++k)
        fputc(k < full ? '#' : ' ', f);
    fprintf(f, "] %zu/%zu", done, total);
    if (done >= total)
        fputc('\n', f);
    fflush(f);
}

int rbft_have_ffmpeg(void)
{
    const char *path = getenv("PATH");
    char dir[4096], exe[4200];
    const char *p = path;
    while (p && *p) {
        const char *colon = strchr(p, ':');
        size_t n = colon ? (size_t)(colon - p) : strlen(p);
        if (n > 0 && n < sizeof dir) {
            memcpy(dir, p, n);
            dir[n] = '\0';
            snprintf(exe, sizeof exe, "%s/ffmpeg", dir);
            if (access(exe, X_OK) == 0)
                return 1;
        }
        p = colon ? colon + 1 : NULL;
    }
    return 0;
}

/* Reads the child's stderr to its end; keeps the first cap - 1 bytes. */
static void read_all(int fd, char *buf, size_t cap)
{
    size_t len = 0;
    char sink[512];
    for (;;) {
        ssize_t n = len + 1 < cap ? read(fd, buf + len, cap - 1 - len) : read(fd, sink, sizeof sink);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        if (len + 1 < cap)
            len += (size_t)n;
    }
    while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
        --len;
    buf[len] = '\0';
}

/* ffmpeg encodes into the new file of commit c (an unnamed file in the MP4's
 * directory); 0, or -1 with the reason in c. */
static int run_ffmpeg(rbf_commit *c, const char *pattern, const char *rate, const char *start)
{
    char out[4200], said[1024], why[256];
    int pipe_fd[2], status = 0;
    pid_t pid;
    rbf_commit_child_path(c, out, sizeof out);
    if (pipe(pipe_fd) != 0) {
        rbf_commit_fail(c, "cannot start ffmpeg: no pipe");
        return -1;
    }
    fflush(stdout);
    fflush(stderr);
    pid = fork();
    if (pid < 0) {
        close(pipe_fd[0]);
        close(pipe_fd[1]);
        rbf_commit_fail(c, "cannot start ffmpeg: fork failed");
        return -1;
    }
    if (pid == 0) {
        /* -f mp4: the output's name (a temporary) says nothing of the format */
        char *argv[] = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-framerate",
                        (char *)rate, "-start_number", (char *)start, "-i", (char *)pattern,
                        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                        "-f", "mp4", out, NULL};
        close(pipe_fd[0]);
        dup2(pipe_fd[1], STDERR_FILENO);
        close(pipe_fd[1]);
        execvp("ffmpeg", argv);
        _exit(127);
    }
    close(pipe_fd[1]);
    read_all(pipe_fd[0], said, sizeof said);
    close(pipe_fd[0]);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    /* ffmpeg at -loglevel error prints only errors, and can print one ("Error
     * writing trailer") yet exit 0: its exit, its words and the file all count */
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        snprintf(why, sizeof why, "ffmpeg failed (%s %d)%s%.160s",
                 WIFEXITED(status) ? "status" : "signal",
                 WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status), said[0] ? ": " : "",
                 said);
        rbf_commit_fail(c, why);
        return -1;
    }
    if (said[0]) {
        snprintf(why, sizeof why, "ffmpeg reported an error: %.200s", said);
        rbf_commit_fail(c, why);
        return -1;
    }
    if (!c->in_place && !rbft_mp4_is_complete(c->fd, said, sizeof said)) {
        snprintf(why, sizeof why, "ffmpeg's output is not a complete MP4: %.200s", said);
        rbf_commit_fail(c, why);
        return -1;
    }
    return 0;
}

rbft_status rbft_encode_mp4(const char *output, int digits, size_t first, int fps,
                            const char *mp4, rbft_error *err)
{
    char pattern[4200], rate[32], start[32];
    rbf_commit c;
    if (!rbft_frame_path(output, 0, digits, 1, pattern, sizeof pattern))
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--mp4: output path too long");
    snprintf(rate, sizeof rate, "%d", fps);
    snprintf(start, sizeof start, "%zu", first);
    /* all or nothing (commit_file.h): the old MP4 stays until the new one is
     * complete */
    if (rbf_commit_begin(&c, "--mp4", mp4) != 0)
        return rbft_fail(err, RBFT_ERR_IO, "%s", c.message);
    run_ffmpeg(&c, pattern, rate, start);
    if (rbf_commit_finish(&c) != 0)
        return rbft_fail(err, RBFT_ERR_IO, "%s", c.message);
    return RBFT_OK;
}
