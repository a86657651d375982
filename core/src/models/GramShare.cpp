#include "koopman/models/GramShare.h"

namespace koopman {

namespace {
thread_local const GramShareScope* currentScope = nullptr;
} // namespace

const Vector& SharedGram::eigenvalues(const std::function<Vector()>& compute) const {
    std::call_once(once_, [&] { eigenvalues_ = compute(); });
    return eigenvalues_;
}

void GramShare::expect(const std::string& key, int users) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_[key].usersLeft += users;
}

std::shared_ptr<const SharedGram>
GramShare::take(const std::string& key, const std::function<bool(const SharedGram&)>& fits,
                bool* streamHere) {
    if (streamHere)
        *streamHere = false;
    std::unique_lock<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end())
        return nullptr;
    // A twin that runs beside this fit is streaming the same Gram: wait for it rather than
    // stream it again (its entry stays: this fit has not counted itself as a user yet).
    streamed_.wait(lock, [&] { return it->second.gram || !it->second.streaming; });
    std::shared_ptr<const SharedGram> gram = it->second.gram;
    if (gram && !fits(*gram))
        gram.reset();
    if (!it->second.gram && streamHere) {
        it->second.streaming = true; // this fit streams it; the others wait for store/abandon
        *streamHere = true;
    }
    // The last user takes the entry with it: a sweep holds a Gram only while fits of its
    // key are still to come.
    it->second.usersLeft -= 1;
    if (it->second.usersLeft <= 0 && !it->second.streaming)
        entries_.erase(it);
    if (gram)
        ++reused_;
    return gram;
}

void GramShare::store(const std::string& key, std::shared_ptr<const SharedGram> gram) {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        const auto it = entries_.find(key);
        if (it == entries_.end())
            return;
        it->second.streaming = false;
        if (it->second.usersLeft <= 0) // no user left: nobody to hand it to
            entries_.erase(it);
        else if (!it->second.gram) {
            it->second.gram = std::move(gram);
            ++stored_;
        }
    }
    streamed_.notify_all();
}

void GramShare::abandon(const std::string& key) {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        const auto it = entries_.find(key);
        if (it == entries_.end() || !it->second.streaming)
            return;
        it->second.streaming = false; // a waiting twin streams it itself
        if (it->second.usersLeft <= 0)
            entries_.erase(it);
    }
    streamed_.notify_all();
}

int GramShare::stored() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stored_;
}

int GramShare::reused() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return reused_;
}

GramShareScope::GramShareScope(GramShare* share, std::string key)
    : share_(share), key_(std::move(key)), outer_(currentScope) {
    currentScope = share_ ? this : outer_;
}

GramShareScope::~GramShareScope() {
    currentScope = outer_;
}

const GramShareScope* GramShareScope::current() {
    return currentScope;
}

} // namespace koopman
