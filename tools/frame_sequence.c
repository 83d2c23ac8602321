/* Numbered frames, progress bar, MP4 through ffmpeg (frame_sequence.h). */
#define _POSIX_C_SOURCE 200809L
#include "frame_sequence.h"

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

rbft_status rbft_encode_mp4(const char *output, int digits, size_t first, int fps,
                            const char *mp4, rbft_error *err)
{
    char pattern[4200], rate[32], start[32];
    pid_t pid;
    int status = 0;
    if (!rbft_frame_path(output, 0, digits, 1, pattern, sizeof pattern))
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--mp4: output path too long");
    snprintf(rate, sizeof rate, "%d", fps);
    snprintf(start, sizeof start, "%zu", first);
    fflush(stdout);
    fflush(stderr);
    pid = fork();
    if (pid < 0)
        return rbft_fail(err, RBFT_ERR_IO, "--mp4: cannot start ffmpeg: %s", strerror(errno));
    if (pid == 0) {
        char *argv[] = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-framerate",
                        rate, "-start_number", start, "-i", pattern, "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                        "-pix_fmt", "yuv420p", (char *)mp4, NULL};
        execvp("ffmpeg", argv);
        _exit(127);
    }
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return rbft_fail(err, RBFT_ERR_IO, "--mp4 '%s': ffmpeg failed (status %d)", mp4,
                         WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return RBFT_OK;
}
